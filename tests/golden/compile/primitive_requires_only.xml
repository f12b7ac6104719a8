<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="enter">
  <BehaviorTree ID="Pass">
    <Sequence>
      <door_open/>
      <walk_through/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="enter">
    <SubTree ID="Pass"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="walk_through"/>
    <Condition ID="door_open"/>
    <SubTree ID="Pass"/>
    <SubTree ID="enter"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="t">
  <BehaviorTree ID="t">
    <Sequence>
      <a/>
      <b/>
      <ok/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="a"/>
    <Action ID="b"/>
    <Condition ID="ok"/>
    <SubTree ID="t"/>
  </TreeNodesModel>
</root>

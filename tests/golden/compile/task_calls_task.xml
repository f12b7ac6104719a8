<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="main_task">
  <BehaviorTree ID="helper">
    <work/>
  </BehaviorTree>
  <BehaviorTree ID="other">
    <SubTree ID="helper"/>
  </BehaviorTree>
  <BehaviorTree ID="main_task">
    <Sequence>
      <SubTree ID="other"/>
      <SubTree ID="helper"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="work"/>
    <SubTree ID="helper"/>
    <SubTree ID="main_task"/>
    <SubTree ID="other"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="attempt">
  <BehaviorTree ID="placeholder">
    <AlwaysSuccess/>
  </BehaviorTree>
  <BehaviorTree ID="attempt">
    <Sequence>
      <Fallback>
        <AlwaysFailure/>
        <work/>
      </Fallback>
      <SubTree ID="placeholder"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="work"/>
    <SubTree ID="attempt"/>
    <SubTree ID="placeholder"/>
  </TreeNodesModel>
</root>

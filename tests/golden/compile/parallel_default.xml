<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="perform">
  <BehaviorTree ID="perform">
    <Sequence>
      <Parallel>
        <wave/>
        <speak/>
      </Parallel>
      <Parallel>
        <speak/>
        <wave/>
      </Parallel>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="speak"/>
    <Action ID="wave"/>
    <SubTree ID="perform"/>
  </TreeNodesModel>
</root>

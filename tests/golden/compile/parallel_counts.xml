<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="perform">
  <BehaviorTree ID="perform">
    <Sequence>
      <Parallel success_count="2" failure_count="1">
        <wave/>
        <speak/>
        <blink/>
      </Parallel>
      <Parallel success_count="-1">
        <wave/>
        <speak/>
      </Parallel>
      <Parallel failure_count="2">
        <wave/>
        <speak/>
      </Parallel>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="blink"/>
    <Action ID="speak"/>
    <Action ID="wave"/>
    <SubTree ID="perform"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="steps">
  <BehaviorTree ID="steps">
    <SequenceWithMemory>
      <step_one/>
      <step_two/>
      <step_three/>
    </SequenceWithMemory>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="step_one"/>
    <Action ID="step_three"/>
    <Action ID="step_two"/>
    <SubTree ID="steps"/>
  </TreeNodesModel>
</root>

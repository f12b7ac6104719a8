<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="walk">
  <BehaviorTree ID="walk">
    <Fallback>
      <at_goal/>
      <RetryUntilSuccessful num_attempts="-1">
        <Sequence>
          <step/>
          <at_goal/>
        </Sequence>
      </RetryUntilSuccessful>
    </Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="step"/>
    <Condition ID="at_goal"/>
    <SubTree ID="walk"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="pick_up">
  <BehaviorTree ID="pick_up">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3">
        <grasp/>
      </RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="-1">
        <Sequence>
          <grasp/>
          <lift/>
        </Sequence>
      </RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="grasp"/>
    <Action ID="lift"/>
    <SubTree ID="pick_up"/>
  </TreeNodesModel>
</root>

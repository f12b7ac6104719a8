<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="flip_duster">
  <BehaviorTree ID="flip_duster">
    <Fallback>
      <flipped/>
      <RetryUntilSuccessful num_attempts="3">
        <Sequence>
          <flip/>
          <wait_a_bit/>
          <flipped/>
        </Sequence>
      </RetryUntilSuccessful>
    </Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="flip"/>
    <Action ID="wait_a_bit"/>
    <Condition ID="flipped"/>
    <SubTree ID="flip_duster"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<!-- Only standard nodes: no TreeNodesModel is needed. -->
<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3">
        <AlwaysFailure/>
      </RetryUntilSuccessful>
      <Inverter>
        <AlwaysFailure/>
      </Inverter>
      <Repeat num_cycles="2">
        <AlwaysSuccess/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="shapes">
  <BehaviorTree ID="one">
    <a/>
  </BehaviorTree>
  <BehaviorTree ID="two">
    <Sequence>
      <a/>
      <b/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="shapes">
    <Sequence>
      <SubTree ID="one"/>
      <SubTree ID="two"/>
      <Fallback>
        <a/>
      </Fallback>
      <RetryUntilSuccessful num_attempts="2">
        <a/>
      </RetryUntilSuccessful>
      <IfThenElse>
        <AlwaysSuccess/>
        <Sequence>
          <a/>
          <b/>
        </Sequence>
        <b/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="a"/>
    <Action ID="b"/>
    <SubTree ID="one"/>
    <SubTree ID="shapes"/>
    <SubTree ID="two"/>
  </TreeNodesModel>
</root>

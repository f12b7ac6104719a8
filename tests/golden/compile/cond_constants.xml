<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="constants">
  <BehaviorTree ID="Always">
    <Sequence>
      <AlwaysSuccess/>
      <Fallback>
        <AlwaysFailure/>
        <go/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="constants">
    <Sequence>
      <AlwaysSuccess/>
      <IfThenElse>
        <Fallback>
          <AlwaysFailure/>
          <ready/>
        </Fallback>
        <go/>
        <AlwaysSuccess/>
      </IfThenElse>
      <WhileDoElse>
        <Inverter>
          <AlwaysFailure/>
        </Inverter>
        <SubTree ID="Always"/>
        <AlwaysSuccess/>
      </WhileDoElse>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="go"/>
    <Condition ID="ready"/>
    <SubTree ID="Always"/>
    <SubTree ID="constants"/>
  </TreeNodesModel>
</root>

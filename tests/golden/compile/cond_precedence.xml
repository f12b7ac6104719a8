<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="logic">
  <BehaviorTree ID="logic">
    <Sequence>
      <Fallback>
        <a/>
        <Sequence>
          <b/>
          <c/>
        </Sequence>
      </Fallback>
      <Sequence>
        <Fallback>
          <a/>
          <b/>
        </Fallback>
        <c/>
      </Sequence>
      <Sequence>
        <Inverter>
          <a/>
        </Inverter>
        <b/>
      </Sequence>
      <Inverter>
        <Sequence>
          <a/>
          <b/>
        </Sequence>
      </Inverter>
      <Fallback>
        <Sequence>
          <a/>
          <b/>
          <c/>
        </Sequence>
        <d/>
      </Fallback>
      <Sequence>
        <Sequence>
          <a/>
          <b/>
        </Sequence>
        <c/>
      </Sequence>
      <Inverter>
        <Inverter>
          <a/>
        </Inverter>
      </Inverter>
      <act/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="act"/>
    <Condition ID="a"/>
    <Condition ID="b"/>
    <Condition ID="c"/>
    <Condition ID="d"/>
    <SubTree ID="logic"/>
  </TreeNodesModel>
</root>

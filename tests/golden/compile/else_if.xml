<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="climate">
  <BehaviorTree ID="climate">
    <Sequence>
      <IfThenElse>
        <hot/>
        <fan/>
        <IfThenElse>
          <cold/>
          <heater/>
          <IfThenElse>
            <Sequence>
              <Inverter>
                <hot/>
              </Inverter>
              <Inverter>
                <cold/>
              </Inverter>
            </Sequence>
            <idle/>
          </IfThenElse>
        </IfThenElse>
      </IfThenElse>
      <IfThenElse>
        <hot/>
        <fan/>
        <IfThenElse>
          <cold/>
          <heater/>
          <AlwaysSuccess/>
        </IfThenElse>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="fan"/>
    <Action ID="heater"/>
    <Action ID="idle"/>
    <Condition ID="cold"/>
    <Condition ID="hot"/>
    <SubTree ID="climate"/>
  </TreeNodesModel>
</root>

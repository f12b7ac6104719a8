<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="leave_house">
  <BehaviorTree ID="leave_house">
    <Sequence>
      <IfThenElse>
        <raining/>
        <take_umbrella/>
        <AlwaysSuccess/>
      </IfThenElse>
      <IfThenElse>
        <raining/>
        <take_umbrella/>
      </IfThenElse>
      <IfThenElse>
        <raining/>
        <Sequence>
          <take_umbrella/>
          <take_hat/>
        </Sequence>
        <take_hat/>
      </IfThenElse>
      <go_out/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="go_out"/>
    <Action ID="take_hat"/>
    <Action ID="take_umbrella"/>
    <Condition ID="raining"/>
    <SubTree ID="leave_house"/>
  </TreeNodesModel>
</root>

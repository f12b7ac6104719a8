<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="morning">
  <BehaviorTree ID="LightsOn">
    <Fallback>
      <lights_on/>
      <switch_on/>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="morning">
    <SubTree ID="LightsOn"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="switch_on"/>
    <Condition ID="lights_on"/>
    <SubTree ID="LightsOn"/>
    <SubTree ID="morning"/>
  </TreeNodesModel>
</root>

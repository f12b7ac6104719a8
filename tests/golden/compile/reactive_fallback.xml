<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="approach">
  <BehaviorTree ID="approach">
    <ReactiveFallback>
      <goal_reached/>
      <move_closer/>
    </ReactiveFallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="move_closer"/>
    <Condition ID="goal_reached"/>
    <SubTree ID="approach"/>
  </TreeNodesModel>
</root>

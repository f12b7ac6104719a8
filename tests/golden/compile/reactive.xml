<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="patrol">
  <BehaviorTree ID="patrol">
    <ReactiveSequence>
      <battery_ok/>
      <path_clear/>
      <drive/>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="drive"/>
    <Condition ID="battery_ok"/>
    <Condition ID="path_clear"/>
    <SubTree ID="patrol"/>
  </TreeNodesModel>
</root>

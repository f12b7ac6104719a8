<?xml version="1.0" encoding="UTF-8"?>
<!-- Leaves that no TreeNodesModel declares: declarations are inferred (W102). -->
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <ReactiveSequence>
      <battery_ok/>
      <drive speed="0.5" to="dock"/>
    </ReactiveSequence>
  </BehaviorTree>
</root>

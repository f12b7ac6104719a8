<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="get_in">
  <BehaviorTree ID="get_in">
    <Fallback>
      <use_key/>
      <pick_lock/>
      <knock/>
    </Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="knock"/>
    <Action ID="pick_lock"/>
    <Action ID="use_key"/>
    <SubTree ID="get_in"/>
  </TreeNodesModel>
</root>

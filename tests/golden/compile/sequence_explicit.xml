<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="get_in">
  <BehaviorTree ID="get_in">
    <Fallback>
      <Sequence>
        <fetch_key/>
        <unlock/>
      </Sequence>
      <knock/>
    </Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="fetch_key"/>
    <Action ID="knock"/>
    <Action ID="unlock"/>
    <SubTree ID="get_in"/>
  </TreeNodesModel>
</root>

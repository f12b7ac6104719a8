<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="find">
  <BehaviorTree ID="find">
    <Timeout msec="2500">
      <search/>
    </Timeout>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="search"/>
    <SubTree ID="find"/>
  </TreeNodesModel>
</root>

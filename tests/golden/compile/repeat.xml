<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="knock_knock">
  <BehaviorTree ID="knock_knock">
    <Sequence>
      <Repeat num_cycles="3">
        <knock/>
      </Repeat>
      <Repeat num_cycles="0">
        <knock/>
      </Repeat>
      <Repeat num_cycles="-1">
        <Sequence>
          <knock/>
          <knock/>
        </Sequence>
      </Repeat>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="knock"/>
    <SubTree ID="knock_knock"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="test_lock">
  <BehaviorTree ID="test_lock">
    <Sequence>
      <Inverter>
        <try_door/>
      </Inverter>
      <Inverter>
        <Sequence>
          <listen/>
          <try_door/>
        </Sequence>
      </Inverter>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="listen"/>
    <Action ID="try_door"/>
    <SubTree ID="test_lock"/>
  </TreeNodesModel>
</root>

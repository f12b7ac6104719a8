<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="monitor">
  <BehaviorTree ID="monitor">
    <KeepRunningUntilFailure>
      <Sequence>
        <sense/>
        <react/>
      </Sequence>
    </KeepRunningUntilFailure>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="react"/>
    <Action ID="sense"/>
    <SubTree ID="monitor"/>
  </TreeNodesModel>
</root>

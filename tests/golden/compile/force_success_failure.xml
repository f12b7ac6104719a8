<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="forced">
  <BehaviorTree ID="forced">
    <Sequence>
      <ForceSuccess>
        <optional_step/>
      </ForceSuccess>
      <Fallback>
        <ForceFailure>
          <doomed_step/>
        </ForceFailure>
        <optional_step/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="doomed_step"/>
    <Action ID="optional_step"/>
    <SubTree ID="forced"/>
  </TreeNodesModel>
</root>

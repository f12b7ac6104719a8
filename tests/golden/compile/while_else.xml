<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="clean">
  <BehaviorTree ID="clean">
    <Sequence>
      <WhileDoElse>
        <dirty/>
        <scrub/>
        <AlwaysSuccess/>
      </WhileDoElse>
      <WhileDoElse>
        <dirty/>
        <scrub/>
      </WhileDoElse>
      <WhileDoElse>
        <busy/>
        <rest/>
        <Sequence>
          <scrub/>
          <rest/>
        </Sequence>
      </WhileDoElse>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="rest"/>
    <Action ID="scrub"/>
    <Condition ID="busy"/>
    <Condition ID="dirty"/>
    <SubTree ID="clean"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="hello">
  <BehaviorTree ID="Greet" _description="Wave once, if the path is clear.">
    <Sequence>
      <clear/>
      <wave times="1"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="greet_all" _description="Greet everyone: a 'quoted' \ backslash.">
    <Sequence>
      <SubTree ID="Greet"/>
      <wave times="2"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="hello" _description="The entry point.">
    <SubTree ID="greet_all"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="wave" _description="Wave `times` times.&#9;Politely.">
      <input_port name="times" type="int">Int</input_port>
    </Action>
    <Condition ID="clear" _description="Nothing &lt;blocks&gt; the &quot;path&quot; &amp; the arm."/>
    <SubTree ID="Greet"/>
    <SubTree ID="greet_all"/>
    <SubTree ID="hello"/>
  </TreeNodesModel>
</root>

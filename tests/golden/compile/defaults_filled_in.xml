<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="day">
  <BehaviorTree ID="commute">
    <travel to="{to}" speed="{speed}" retries="2"/>
  </BehaviorTree>
  <BehaviorTree ID="day">
    <Sequence>
      <travel to="home" speed="slow" retries="2"/>
      <travel to="home" speed="slow" retries="5"/>
      <SubTree ID="commute" to="away" speed="fast"/>
      <SubTree ID="commute" to="home" speed="fast"/>
      <SubTree ID="commute" to="away" speed="slow"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="travel">
      <input_port name="to" type="std::string">Location</input_port>
      <input_port name="speed" type="std::string" default="slow">Speed: one of slow, fast</input_port>
      <input_port name="retries" type="int" default="2">Int</input_port>
    </Action>
    <SubTree ID="commute">
      <input_port name="to" type="std::string" default="away">Location</input_port>
      <input_port name="speed" type="std::string" default="fast">Speed: one of slow, fast</input_port>
    </SubTree>
    <SubTree ID="day"/>
  </TreeNodesModel>
</root>

<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="stage_camera">
  <BehaviorTree ID="MoveTo" _description="Move to `des` (NL2BT MoveTo1): fails when `des` is absent, skips when already there.">
    <Sequence>
      <exists target="{des}"/>
      <Fallback>
        <at target="{des}"/>
        <move_to target="{des}"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="OpenPump">
    <Sequence>
      <pump_ready/>
      <Fallback>
        <pump_open/>
        <open_pump/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="ClosePump">
    <Sequence>
      <pump_ready/>
      <Fallback>
        <Inverter>
          <pump_open/>
        </Inverter>
        <close_pump/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="stage_camera">
    <Sequence>
      <SubTree ID="MoveTo" des="front_camera"/>
      <SubTree ID="OpenPump"/>
      <SubTree ID="MoveTo" des="platform"/>
      <SubTree ID="ClosePump"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="close_pump" _description="Switch the vacuum pump off, releasing the part."/>
    <Action ID="move_to" _description="Move the suction cup to `target`, aligning with it.">
      <input_port name="target" type="std::string">Location</input_port>
    </Action>
    <Action ID="open_pump" _description="Switch the vacuum pump on."/>
    <Condition ID="at" _description="The suction cup is at `target`.">
      <input_port name="target" type="std::string">Location</input_port>
    </Condition>
    <Condition ID="exists" _description="`target` is present in the cell.">
      <input_port name="target" type="std::string">Location</input_port>
    </Condition>
    <Condition ID="pump_open" _description="The pump is on: the cup holds what it touches."/>
    <Condition ID="pump_ready" _description="The vacuum pump is powered and ready."/>
    <SubTree ID="ClosePump"/>
    <SubTree ID="MoveTo">
      <input_port name="des" type="std::string">Location</input_port>
    </SubTree>
    <SubTree ID="OpenPump"/>
    <SubTree ID="stage_camera"/>
  </TreeNodesModel>
</root>

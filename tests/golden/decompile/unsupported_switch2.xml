<?xml version="1.0" encoding="UTF-8"?>
<!-- Switch2 has no counterpart in the skill language (E043). -->
<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Switch2 variable="{mode}" case_1="a" case_2="b">
      <AlwaysSuccess/>
      <AlwaysSuccess/>
      <AlwaysFailure/>
    </Switch2>
  </BehaviorTree>
</root>

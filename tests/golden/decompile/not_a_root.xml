<?xml version="1.0" encoding="UTF-8"?>
<!-- The root element must be <root> (E042). -->
<BehaviorTree ID="Main">
  <AlwaysSuccess/>
</BehaviorTree>

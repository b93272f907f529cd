<?xml version="1.0" encoding="UTF-8"?>
<!-- The ego's SUMO type for scenarios on networks that do not define one
     (the corridors' demand files carry the same type). The twin moves the
     ego itself; SUMO uses the type for its size and for other vehicles'
     reactions to it. -->
<additional>
    <vType id="ego" vClass="passenger" length="4.5" width="1.82" accel="2.0" decel="3.0" emergencyDecel="6" sigma="0" color="1,0,0"/>
</additional>

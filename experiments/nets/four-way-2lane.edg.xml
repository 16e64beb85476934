<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="WC" from="W" to="C" priority="3" numLanes="2" speed="13.89"/>
    <edge id="CW" from="C" to="W" priority="3" numLanes="2" speed="13.89"/>
    <edge id="EC" from="E" to="C" priority="3" numLanes="2" speed="13.89"/>
    <edge id="CE" from="C" to="E" priority="3" numLanes="2" speed="13.89"/>
    <edge id="NC" from="N" to="C" priority="1" numLanes="1" speed="11.11"/>
    <edge id="CN" from="C" to="N" priority="1" numLanes="1" speed="11.11"/>
    <edge id="SC" from="S" to="C" priority="1" numLanes="1" speed="11.11"/>
    <edge id="CS" from="C" to="S" priority="1" numLanes="1" speed="11.11"/>
</edges>

<?xml version="1.0" encoding="UTF-8"?>
<!-- 50 km/h everywhere. Main road edges carry priority 2, the side road priority 1. -->
<edges>
    <edge id="N2F" from="N" to="F" priority="2" numLanes="1" speed="13.89"/>
    <edge id="F2C" from="F" to="C" priority="2" numLanes="2" speed="13.89"/>
    <edge id="C2N" from="C" to="N" priority="2" numLanes="1" speed="13.89"/>
    <edge id="S2C" from="S" to="C" priority="2" numLanes="1" speed="13.89"/>
    <edge id="C2S" from="C" to="S" priority="2" numLanes="1" speed="13.89"/>
    <edge id="E2C" from="E" to="C" priority="1" numLanes="1" speed="13.89"/>
    <edge id="C2E" from="C" to="E" priority="1" numLanes="1" speed="13.89"/>
</edges>

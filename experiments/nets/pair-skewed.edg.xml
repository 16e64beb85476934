<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="WA" from="W" to="A" priority="2" numLanes="1" speed="13.89"/>
    <edge id="AW" from="A" to="W" priority="2" numLanes="1" speed="13.89"/>
    <edge id="AB" from="A" to="B" priority="2" numLanes="1" speed="13.89"/>
    <edge id="BA" from="B" to="A" priority="2" numLanes="1" speed="13.89"/>
    <edge id="BE" from="B" to="E" priority="2" numLanes="1" speed="13.89"/>
    <edge id="EB" from="E" to="B" priority="2" numLanes="1" speed="13.89"/>
    <edge id="ANA" from="AN" to="A" priority="1" numLanes="1" speed="11.11"/>
    <edge id="AAN" from="A" to="AN" priority="1" numLanes="1" speed="11.11"/>
    <edge id="ASA" from="AS" to="A" priority="1" numLanes="1" speed="11.11"/>
    <edge id="AAS" from="A" to="AS" priority="1" numLanes="1" speed="11.11"/>
    <edge id="BSB" from="BS" to="B" priority="1" numLanes="1" speed="11.11"/>
    <edge id="BBS" from="B" to="BS" priority="1" numLanes="1" speed="11.11"/>
</edges>

<?xml version="1.0" encoding="UTF-8"?>
<!-- One lane per direction, 50 km/h; the W-E road has priority 2, side roads priority 1. -->
<edges>
    <edge id="W2J1" from="W" to="J1" priority="2" numLanes="1" speed="13.89"/>
    <edge id="J12W" from="J1" to="W" priority="2" numLanes="1" speed="13.89"/>
    <edge id="J12J2" from="J1" to="J2" priority="2" numLanes="1" speed="13.89"/>
    <edge id="J22J1" from="J2" to="J1" priority="2" numLanes="1" speed="13.89"/>
    <edge id="J22J3" from="J2" to="J3" priority="2" numLanes="1" speed="13.89"/>
    <edge id="J32J2" from="J3" to="J2" priority="2" numLanes="1" speed="13.89"/>
    <edge id="J32E" from="J3" to="E" priority="2" numLanes="1" speed="13.89"/>
    <edge id="E2J3" from="E" to="J3" priority="2" numLanes="1" speed="13.89"/>
    <edge id="S12J1" from="S1" to="J1" priority="1" numLanes="1" speed="13.89"/>
    <edge id="J12S1" from="J1" to="S1" priority="1" numLanes="1" speed="13.89"/>
    <edge id="N22J2" from="N2" to="J2" priority="1" numLanes="1" speed="13.89"/>
    <edge id="J22N2" from="J2" to="N2" priority="1" numLanes="1" speed="13.89"/>
    <edge id="S32J3" from="S3" to="J3" priority="1" numLanes="1" speed="13.89"/>
    <edge id="J32S3" from="J3" to="S3" priority="1" numLanes="1" speed="13.89"/>
</edges>

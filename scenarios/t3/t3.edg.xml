<?xml version="1.0" encoding="UTF-8"?>
<!-- One lane per direction, 50 km/h. Main road edges carry the higher priority. -->
<edges>
    <edge id="W2C" from="W" to="C" priority="2" numLanes="1" speed="13.89"/>
    <edge id="C2W" from="C" to="W" priority="2" numLanes="1" speed="13.89"/>
    <edge id="E2C" from="E" to="C" priority="2" numLanes="1" speed="13.89"/>
    <edge id="C2E" from="C" to="E" priority="2" numLanes="1" speed="13.89"/>
    <edge id="S2C" from="S" to="C" priority="1" numLanes="1" speed="13.89"/>
    <edge id="C2S" from="C" to="S" priority="1" numLanes="1" speed="13.89"/>
</edges>

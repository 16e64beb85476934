<?xml version="1.0" encoding="UTF-8"?>
<!-- The fork: the single lane from N feeds both lanes of F2C; lane 0 goes straight to S,
     lane 1 (the pocket) turns left to E. -->
<connections>
    <connection from="N2F" to="F2C" fromLane="0" toLane="0"/>
    <connection from="N2F" to="F2C" fromLane="0" toLane="1"/>
    <connection from="F2C" to="C2S" fromLane="0" toLane="0"/>
    <connection from="F2C" to="C2E" fromLane="1" toLane="0"/>
    <connection from="S2C" to="C2N" fromLane="0" toLane="0"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0"/>
    <connection from="E2C" to="C2N" fromLane="0" toLane="0"/>
    <connection from="E2C" to="C2S" fromLane="0" toLane="0"/>
</connections>

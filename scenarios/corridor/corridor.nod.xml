<?xml version="1.0" encoding="UTF-8"?>
<!-- corridor: three T junctions 300 m apart on one priority road W-E; side roads alternate
     sides (S1 south of J1, N2 north of J2, S3 south of J3). -->
<nodes>
    <node id="W" x="-250.0" y="0.0" type="priority"/>
    <node id="J1" x="0.0" y="0.0" type="priority"/>
    <node id="J2" x="300.0" y="0.0" type="priority"/>
    <node id="J3" x="600.0" y="0.0" type="priority"/>
    <node id="E" x="850.0" y="0.0" type="priority"/>
    <node id="S1" x="0.0" y="-250.0" type="priority"/>
    <node id="N2" x="300.0" y="250.0" type="priority"/>
    <node id="S3" x="600.0" y="-250.0" type="priority"/>
</nodes>

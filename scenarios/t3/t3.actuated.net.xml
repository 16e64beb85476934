<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T17:16:21.666896+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <sumo-net-file value="/work/main/scenarios/t3/t3.net.xml"/>
    </input>

    <output>
        <output-file value="/work/main/scenarios/t3/t3.actuated.net.xml"/>
    </output>

    <processing>
        <geometry.min-radius.fix.railways value="false"/>
        <geometry.avoid-overlap value="false"/>
        <geometry.max-grade.fix value="false"/>
        <offset.disable-normalization value="true"/>
    </processing>

    <tls_building>
        <tls.set value="C"/>
        <tls.allred.time value="2"/>
        <tls.default-type value="actuated"/>
    </tls_building>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" avoidOverlap="0" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-250.00,-250.00,250.00,0.00" origBoundary="-250.00,-250.00,250.00,0.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="13.89" length="14.40" shape="7.20,1.60 -7.20,1.60"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="8.00" length="4.07" shape="7.20,1.60 3.35,1.05 3.20,0.96"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.00" length="10.13" shape="3.20,0.96 0.60,-0.60 -1.05,-3.35 -1.60,-7.20"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="6.51" length="9.03" shape="1.60,-7.20 1.95,-4.75 3.00,-3.00 4.75,-1.95 7.20,-1.60"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.00" length="14.19" shape="1.60,-7.20 1.05,-3.35 -0.60,-0.60 -3.35,1.05 -7.20,1.60"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="6.51" length="9.03" shape="-7.20,-1.60 -4.75,-1.95 -3.00,-3.00 -1.95,-4.75 -1.60,-7.20"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="14.40" shape="-7.20,-1.60 7.20,-1.60"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="2">
        <lane id="C2E_0" index="0" speed="13.89" length="242.80" shape="7.20,-1.60 250.00,-1.60"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="1">
        <lane id="C2S_0" index="0" speed="13.89" length="242.80" shape="-1.60,-7.20 -1.60,-250.00"/>
    </edge>
    <edge id="C2W" from="C" to="W" priority="2">
        <lane id="C2W_0" index="0" speed="13.89" length="242.80" shape="-7.20,1.60 -250.00,1.60"/>
    </edge>
    <edge id="E2C" from="E" to="C" priority="2">
        <lane id="E2C_0" index="0" speed="13.89" length="242.80" shape="250.00,1.60 7.20,1.60"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="1">
        <lane id="S2C_0" index="0" speed="13.89" length="242.80" shape="1.60,-250.00 1.60,-7.20"/>
    </edge>
    <edge id="W2C" from="W" to="C" priority="2">
        <lane id="W2C_0" index="0" speed="13.89" length="242.80" shape="-250.00,-1.60 -7.20,-1.60"/>
    </edge>

    <tlLogic id="C" type="actuated" programID="0" offset="0">
        <phase duration="40" state="GgrrGG" minDur="5" maxDur="50"/>
        <phase duration="3"  state="yyrryy"/>
        <phase duration="2"  state="rrrrrr"/>
        <phase duration="40" state="rrGGGr" minDur="5" maxDur="50"/>
        <phase duration="3"  state="rryyyr"/>
        <phase duration="2"  state="rrrrrr"/>
    </tlLogic>

    <junction id="C" type="traffic_light" x="0.00" y="0.00" incLanes="E2C_0 S2C_0 W2C_0" intLanes=":C_0_0 :C_6_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0" shape="7.20,3.20 7.20,-3.20 4.98,-3.64 4.20,-4.20 3.64,-4.98 3.31,-5.98 3.20,-7.20 -3.20,-7.20 -3.64,-4.98 -4.20,-4.20 -4.98,-3.64 -5.98,-3.31 -7.20,-3.20 -7.20,3.20">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="250.00" y="0.00" incLanes="C2E_0" intLanes="" shape="250.00,0.00 250.00,-3.20 250.00,0.00"/>
    <junction id="S" type="dead_end" x="0.00" y="-250.00" incLanes="C2S_0" intLanes="" shape="0.00,-250.00 -3.20,-250.00 0.00,-250.00"/>
    <junction id="W" type="dead_end" x="-250.00" y="0.00" incLanes="C2W_0" intLanes="" shape="-250.00,0.00 -250.00,3.20 -250.00,0.00"/>

    <junction id=":C_6_0" type="internal" x="3.20" y="0.96" incLanes=":C_1_0 W2C_0" intLanes=":C_3_0 :C_4_0 :C_5_0"/>

    <connection from="E2C" to="C2W" fromLane="0" toLane="0" via=":C_0_0" tl="C" linkIndex="0" dir="s" state="O"/>
    <connection from="E2C" to="C2S" fromLane="0" toLane="0" via=":C_1_0" tl="C" linkIndex="1" dir="l" state="o"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0" via=":C_2_0" tl="C" linkIndex="2" dir="r" state="o"/>
    <connection from="S2C" to="C2W" fromLane="0" toLane="0" via=":C_3_0" tl="C" linkIndex="3" dir="l" state="o"/>
    <connection from="W2C" to="C2S" fromLane="0" toLane="0" via=":C_4_0" tl="C" linkIndex="4" dir="r" state="O"/>
    <connection from="W2C" to="C2E" fromLane="0" toLane="0" via=":C_5_0" tl="C" linkIndex="5" dir="s" state="O"/>

    <connection from=":C_0" to="C2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_1" to="C2S" fromLane="0" toLane="0" via=":C_6_0" dir="l" state="m"/>
    <connection from=":C_6" to="C2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_2" to="C2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_3" to="C2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_4" to="C2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_5" to="C2E" fromLane="0" toLane="0" dir="s" state="M"/>

</net>

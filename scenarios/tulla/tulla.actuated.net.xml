<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T17:16:22.001015+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <sumo-net-file value="/work/main/scenarios/tulla/tulla.net.xml"/>
    </input>

    <output>
        <output-file value="/work/main/scenarios/tulla/tulla.actuated.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,-250.00,250.00,250.00" origBoundary="0.00,-250.00,250.00,250.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="13.89" length="14.83" shape="-4.80,7.20 -4.30,2.54 -3.20,-0.89 -2.10,-3.88 -1.60,-7.20"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="8.00" length="4.07" shape="-1.60,7.20 -1.05,3.35 -0.96,3.20"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.00" length="10.13" shape="-0.96,3.20 0.60,0.60 3.35,-1.05 7.20,-1.60"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="6.51" length="9.03" shape="7.20,1.60 4.75,1.95 3.00,3.00 1.95,4.75 1.60,7.20"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="8.00" length="14.19" shape="7.20,1.60 3.35,1.05 0.60,-0.60 -1.05,-3.35 -1.60,-7.20"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="6.51" length="9.03" shape="1.60,-7.20 1.95,-4.75 3.00,-3.00 4.75,-1.95 7.20,-1.60"/>
    </edge>
    <edge id=":C_5" function="internal">
        <lane id=":C_5_0" index="0" speed="13.89" length="14.40" shape="1.60,-7.20 1.60,7.20"/>
    </edge>
    <edge id=":F_0" function="internal">
        <lane id=":F_0_0" index="0" speed="13.89" length="8.40" shape="-1.60,69.00 -2.10,66.54 -3.20,65.00 -4.30,63.46 -4.80,61.00"/>
        <lane id=":F_0_1" index="1" speed="13.89" length="8.40" shape="-1.60,69.00 -1.60,61.00"/>
    </edge>

    <edge id="C2E" from="C" to="E" priority="1">
        <lane id="C2E_0" index="0" speed="13.89" length="242.80" shape="7.20,-1.60 250.00,-1.60"/>
    </edge>
    <edge id="C2N" from="C" to="N" priority="2">
        <lane id="C2N_0" index="0" speed="13.89" length="242.80" shape="1.60,7.20 1.60,250.00"/>
    </edge>
    <edge id="C2S" from="C" to="S" priority="2">
        <lane id="C2S_0" index="0" speed="13.89" length="242.80" shape="-1.60,-7.20 -1.60,-250.00"/>
    </edge>
    <edge id="E2C" from="E" to="C" priority="1">
        <lane id="E2C_0" index="0" speed="13.89" length="242.80" shape="250.00,1.60 7.20,1.60"/>
    </edge>
    <edge id="F2C" from="F" to="C" priority="2">
        <lane id="F2C_0" index="0" speed="13.89" length="53.80" shape="-4.80,61.00 -4.80,7.20"/>
        <lane id="F2C_1" index="1" speed="13.89" length="53.80" shape="-1.60,61.00 -1.60,7.20"/>
    </edge>
    <edge id="N2F" from="N" to="F" priority="2">
        <lane id="N2F_0" index="0" speed="13.89" length="181.00" shape="-1.60,250.00 -1.60,69.00"/>
    </edge>
    <edge id="S2C" from="S" to="C" priority="2">
        <lane id="S2C_0" index="0" speed="13.89" length="242.80" shape="1.60,-250.00 1.60,-7.20"/>
    </edge>

    <tlLogic id="C" type="actuated" programID="0" offset="0">
        <phase duration="36" state="GgrrGG" minDur="5" maxDur="50"/>
        <phase duration="3"  state="Ggrryy"/>
        <phase duration="6"  state="GGrrrr" minDur="5" maxDur="50"/>
        <phase duration="3"  state="yyrrrr"/>
        <phase duration="2"  state="rrrrrr"/>
        <phase duration="35" state="rrGGGr" minDur="5" maxDur="50"/>
        <phase duration="3"  state="rryyyr"/>
        <phase duration="2"  state="rrrrrr"/>
    </tlLogic>

    <junction id="C" type="traffic_light" x="0.00" y="0.00" incLanes="F2C_0 F2C_1 E2C_0 S2C_0" intLanes=":C_0_0 :C_6_0 :C_2_0 :C_3_0 :C_4_0 :C_5_0" shape="-6.40,7.20 3.20,7.20 3.64,4.98 4.20,4.20 4.98,3.64 5.98,3.31 7.20,3.20 7.20,-3.20 4.98,-3.64 4.20,-4.20 3.64,-4.98 3.31,-5.98 3.20,-7.20 -3.20,-7.20 -3.44,-4.08 -4.03,-1.83 -5.57,1.83 -6.16,4.08">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="250.00" y="0.00" incLanes="C2E_0" intLanes="" shape="250.00,0.00 250.00,-3.20 250.00,0.00"/>
    <junction id="F" type="priority" x="0.00" y="65.00" incLanes="N2F_0" intLanes=":F_0_0 :F_0_1" shape="-3.20,69.00 0.00,69.00 0.00,61.00 -6.40,61.00 -5.57,64.03 -4.03,65.97 -3.44,67.21">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="N" type="dead_end" x="0.00" y="250.00" incLanes="C2N_0" intLanes="" shape="0.00,250.00 3.20,250.00 0.00,250.00"/>
    <junction id="S" type="dead_end" x="0.00" y="-250.00" incLanes="C2S_0" intLanes="" shape="0.00,-250.00 -3.20,-250.00 0.00,-250.00"/>

    <junction id=":C_6_0" type="internal" x="-0.96" y="3.20" incLanes=":C_1_0 S2C_0" intLanes=":C_3_0 :C_4_0 :C_5_0"/>

    <connection from="E2C" to="C2N" fromLane="0" toLane="0" via=":C_2_0" tl="C" linkIndex="2" dir="r" state="o"/>
    <connection from="E2C" to="C2S" fromLane="0" toLane="0" via=":C_3_0" tl="C" linkIndex="3" dir="l" state="o"/>
    <connection from="F2C" to="C2S" fromLane="0" toLane="0" via=":C_0_0" tl="C" linkIndex="0" dir="s" state="O"/>
    <connection from="F2C" to="C2E" fromLane="1" toLane="0" via=":C_1_0" tl="C" linkIndex="1" dir="l" state="o"/>
    <connection from="N2F" to="F2C" fromLane="0" toLane="0" via=":F_0_0" dir="s" state="M"/>
    <connection from="N2F" to="F2C" fromLane="0" toLane="1" via=":F_0_1" dir="s" state="M"/>
    <connection from="S2C" to="C2E" fromLane="0" toLane="0" via=":C_4_0" tl="C" linkIndex="4" dir="r" state="O"/>
    <connection from="S2C" to="C2N" fromLane="0" toLane="0" via=":C_5_0" tl="C" linkIndex="5" dir="s" state="O"/>

    <connection from=":C_0" to="C2S" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_1" to="C2E" fromLane="0" toLane="0" via=":C_6_0" dir="l" state="m"/>
    <connection from=":C_6" to="C2E" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_2" to="C2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_3" to="C2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_4" to="C2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_5" to="C2N" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":F_0" to="F2C" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":F_0" to="F2C" fromLane="1" toLane="1" dir="s" state="M"/>

</net>

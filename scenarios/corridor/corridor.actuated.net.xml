<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T17:16:21.365925+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <sumo-net-file value="/work/main/scenarios/corridor/corridor.net.xml"/>
    </input>

    <output>
        <output-file value="/work/main/scenarios/corridor/corridor.actuated.net.xml"/>
    </output>

    <processing>
        <geometry.min-radius.fix.railways value="false"/>
        <geometry.avoid-overlap value="false"/>
        <geometry.max-grade.fix value="false"/>
        <offset.disable-normalization value="true"/>
    </processing>

    <tls_building>
        <tls.set value="J1,J2,J3"/>
        <tls.allred.time value="2"/>
        <tls.default-type value="actuated"/>
    </tls_building>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" avoidOverlap="0" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-250.00,-250.00,850.00,250.00" origBoundary="-250.00,-250.00,850.00,250.00" projParameter="!"/>

    <edge id=":J1_0" function="internal">
        <lane id=":J1_0_0" index="0" speed="13.89" length="14.40" shape="7.20,1.60 -7.20,1.60"/>
    </edge>
    <edge id=":J1_1" function="internal">
        <lane id=":J1_1_0" index="0" speed="8.00" length="4.07" shape="7.20,1.60 3.35,1.05 3.20,0.96"/>
    </edge>
    <edge id=":J1_6" function="internal">
        <lane id=":J1_6_0" index="0" speed="8.00" length="10.13" shape="3.20,0.96 0.60,-0.60 -1.05,-3.35 -1.60,-7.20"/>
    </edge>
    <edge id=":J1_2" function="internal">
        <lane id=":J1_2_0" index="0" speed="6.51" length="9.03" shape="1.60,-7.20 1.95,-4.75 3.00,-3.00 4.75,-1.95 7.20,-1.60"/>
    </edge>
    <edge id=":J1_3" function="internal">
        <lane id=":J1_3_0" index="0" speed="8.00" length="14.19" shape="1.60,-7.20 1.05,-3.35 -0.60,-0.60 -3.35,1.05 -7.20,1.60"/>
    </edge>
    <edge id=":J1_4" function="internal">
        <lane id=":J1_4_0" index="0" speed="6.51" length="9.03" shape="-7.20,-1.60 -4.75,-1.95 -3.00,-3.00 -1.95,-4.75 -1.60,-7.20"/>
    </edge>
    <edge id=":J1_5" function="internal">
        <lane id=":J1_5_0" index="0" speed="13.89" length="14.40" shape="-7.20,-1.60 7.20,-1.60"/>
    </edge>
    <edge id=":J2_0" function="internal">
        <lane id=":J2_0_0" index="0" speed="6.51" length="9.03" shape="298.40,7.20 298.05,4.75 297.00,3.00 295.25,1.95 292.80,1.60"/>
    </edge>
    <edge id=":J2_1" function="internal">
        <lane id=":J2_1_0" index="0" speed="8.00" length="14.19" shape="298.40,7.20 298.95,3.35 300.60,0.60 303.35,-1.05 307.20,-1.60"/>
    </edge>
    <edge id=":J2_2" function="internal">
        <lane id=":J2_2_0" index="0" speed="6.51" length="9.03" shape="307.20,1.60 304.75,1.95 303.00,3.00 301.95,4.75 301.60,7.20"/>
    </edge>
    <edge id=":J2_3" function="internal">
        <lane id=":J2_3_0" index="0" speed="13.89" length="14.40" shape="307.20,1.60 292.80,1.60"/>
    </edge>
    <edge id=":J2_4" function="internal">
        <lane id=":J2_4_0" index="0" speed="13.89" length="14.40" shape="292.80,-1.60 307.20,-1.60"/>
    </edge>
    <edge id=":J2_5" function="internal">
        <lane id=":J2_5_0" index="0" speed="8.00" length="4.07" shape="292.80,-1.60 296.65,-1.05 296.80,-0.96"/>
    </edge>
    <edge id=":J2_6" function="internal">
        <lane id=":J2_6_0" index="0" speed="8.00" length="10.13" shape="296.80,-0.96 299.40,0.60 301.05,3.35 301.60,7.20"/>
    </edge>
    <edge id=":J3_0" function="internal">
        <lane id=":J3_0_0" index="0" speed="13.89" length="14.40" shape="607.20,1.60 592.80,1.60"/>
    </edge>
    <edge id=":J3_1" function="internal">
        <lane id=":J3_1_0" index="0" speed="8.00" length="4.07" shape="607.20,1.60 603.35,1.05 603.20,0.96"/>
    </edge>
    <edge id=":J3_6" function="internal">
        <lane id=":J3_6_0" index="0" speed="8.00" length="10.13" shape="603.20,0.96 600.60,-0.60 598.95,-3.35 598.40,-7.20"/>
    </edge>
    <edge id=":J3_2" function="internal">
        <lane id=":J3_2_0" index="0" speed="6.51" length="9.03" shape="601.60,-7.20 601.95,-4.75 603.00,-3.00 604.75,-1.95 607.20,-1.60"/>
    </edge>
    <edge id=":J3_3" function="internal">
        <lane id=":J3_3_0" index="0" speed="8.00" length="14.19" shape="601.60,-7.20 601.05,-3.35 599.40,-0.60 596.65,1.05 592.80,1.60"/>
    </edge>
    <edge id=":J3_4" function="internal">
        <lane id=":J3_4_0" index="0" speed="6.51" length="9.03" shape="592.80,-1.60 595.25,-1.95 597.00,-3.00 598.05,-4.75 598.40,-7.20"/>
    </edge>
    <edge id=":J3_5" function="internal">
        <lane id=":J3_5_0" index="0" speed="13.89" length="14.40" shape="592.80,-1.60 607.20,-1.60"/>
    </edge>

    <edge id="E2J3" from="E" to="J3" priority="2">
        <lane id="E2J3_0" index="0" speed="13.89" length="242.80" shape="850.00,1.60 607.20,1.60"/>
    </edge>
    <edge id="J12J2" from="J1" to="J2" priority="2">
        <lane id="J12J2_0" index="0" speed="13.89" length="285.60" shape="7.20,-1.60 292.80,-1.60"/>
    </edge>
    <edge id="J12S1" from="J1" to="S1" priority="1">
        <lane id="J12S1_0" index="0" speed="13.89" length="242.80" shape="-1.60,-7.20 -1.60,-250.00"/>
    </edge>
    <edge id="J12W" from="J1" to="W" priority="2">
        <lane id="J12W_0" index="0" speed="13.89" length="242.80" shape="-7.20,1.60 -250.00,1.60"/>
    </edge>
    <edge id="J22J1" from="J2" to="J1" priority="2">
        <lane id="J22J1_0" index="0" speed="13.89" length="285.60" shape="292.80,1.60 7.20,1.60"/>
    </edge>
    <edge id="J22J3" from="J2" to="J3" priority="2">
        <lane id="J22J3_0" index="0" speed="13.89" length="285.60" shape="307.20,-1.60 592.80,-1.60"/>
    </edge>
    <edge id="J22N2" from="J2" to="N2" priority="1">
        <lane id="J22N2_0" index="0" speed="13.89" length="242.80" shape="301.60,7.20 301.60,250.00"/>
    </edge>
    <edge id="J32E" from="J3" to="E" priority="2">
        <lane id="J32E_0" index="0" speed="13.89" length="242.80" shape="607.20,-1.60 850.00,-1.60"/>
    </edge>
    <edge id="J32J2" from="J3" to="J2" priority="2">
        <lane id="J32J2_0" index="0" speed="13.89" length="285.60" shape="592.80,1.60 307.20,1.60"/>
    </edge>
    <edge id="J32S3" from="J3" to="S3" priority="1">
        <lane id="J32S3_0" index="0" speed="13.89" length="242.80" shape="598.40,-7.20 598.40,-250.00"/>
    </edge>
    <edge id="N22J2" from="N2" to="J2" priority="1">
        <lane id="N22J2_0" index="0" speed="13.89" length="242.80" shape="298.40,250.00 298.40,7.20"/>
    </edge>
    <edge id="S12J1" from="S1" to="J1" priority="1">
        <lane id="S12J1_0" index="0" speed="13.89" length="242.80" shape="1.60,-250.00 1.60,-7.20"/>
    </edge>
    <edge id="S32J3" from="S3" to="J3" priority="1">
        <lane id="S32J3_0" index="0" speed="13.89" length="242.80" shape="601.60,-250.00 601.60,-7.20"/>
    </edge>
    <edge id="W2J1" from="W" to="J1" priority="2">
        <lane id="W2J1_0" index="0" speed="13.89" length="242.80" shape="-250.00,-1.60 -7.20,-1.60"/>
    </edge>

    <tlLogic id="J1" type="actuated" programID="0" offset="0">
        <phase duration="40" state="GgrrGG" minDur="5" maxDur="50"/>
        <phase duration="3"  state="yyrryy"/>
        <phase duration="2"  state="rrrrrr"/>
        <phase duration="40" state="rrGGGr" minDur="5" maxDur="50"/>
        <phase duration="3"  state="rryyyr"/>
        <phase duration="2"  state="rrrrrr"/>
    </tlLogic>
    <tlLogic id="J2" type="actuated" programID="0" offset="0">
        <phase duration="40" state="rrGGGg" minDur="5" maxDur="50"/>
        <phase duration="3"  state="rryyyy"/>
        <phase duration="2"  state="rrrrrr"/>
        <phase duration="40" state="GGGrrr" minDur="5" maxDur="50"/>
        <phase duration="3"  state="yyyrrr"/>
        <phase duration="2"  state="rrrrrr"/>
    </tlLogic>
    <tlLogic id="J3" type="actuated" programID="0" offset="0">
        <phase duration="40" state="GgrrGG" minDur="5" maxDur="50"/>
        <phase duration="3"  state="yyrryy"/>
        <phase duration="2"  state="rrrrrr"/>
        <phase duration="40" state="rrGGGr" minDur="5" maxDur="50"/>
        <phase duration="3"  state="rryyyr"/>
        <phase duration="2"  state="rrrrrr"/>
    </tlLogic>

    <junction id="E" type="dead_end" x="850.00" y="0.00" incLanes="J32E_0" intLanes="" shape="850.00,0.00 850.00,-3.20 850.00,0.00"/>
    <junction id="J1" type="traffic_light" x="0.00" y="0.00" incLanes="J22J1_0 S12J1_0 W2J1_0" intLanes=":J1_0_0 :J1_6_0 :J1_2_0 :J1_3_0 :J1_4_0 :J1_5_0" shape="7.20,3.20 7.20,-3.20 4.98,-3.64 4.20,-4.20 3.64,-4.98 3.31,-5.98 3.20,-7.20 -3.20,-7.20 -3.64,-4.98 -4.20,-4.20 -4.98,-3.64 -5.98,-3.31 -7.20,-3.20 -7.20,3.20">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="J2" type="traffic_light" x="300.00" y="0.00" incLanes="N22J2_0 J32J2_0 J12J2_0" intLanes=":J2_0_0 :J2_1_0 :J2_2_0 :J2_3_0 :J2_4_0 :J2_6_0" shape="296.80,7.20 303.20,7.20 303.64,4.98 304.20,4.20 304.98,3.64 305.98,3.31 307.20,3.20 307.20,-3.20 292.80,-3.20 292.80,3.20 295.02,3.64 295.80,4.20 296.36,4.98 296.69,5.98">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="J3" type="traffic_light" x="600.00" y="0.00" incLanes="E2J3_0 S32J3_0 J22J3_0" intLanes=":J3_0_0 :J3_6_0 :J3_2_0 :J3_3_0 :J3_4_0 :J3_5_0" shape="607.20,3.20 607.20,-3.20 604.98,-3.64 604.20,-4.20 603.64,-4.98 603.31,-5.98 603.20,-7.20 596.80,-7.20 596.36,-4.98 595.80,-4.20 595.02,-3.64 594.02,-3.31 592.80,-3.20 592.80,3.20">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="N2" type="dead_end" x="300.00" y="250.00" incLanes="J22N2_0" intLanes="" shape="300.00,250.00 303.20,250.00 300.00,250.00"/>
    <junction id="S1" type="dead_end" x="0.00" y="-250.00" incLanes="J12S1_0" intLanes="" shape="0.00,-250.00 -3.20,-250.00 0.00,-250.00"/>
    <junction id="S3" type="dead_end" x="600.00" y="-250.00" incLanes="J32S3_0" intLanes="" shape="600.00,-250.00 596.80,-250.00 600.00,-250.00"/>
    <junction id="W" type="dead_end" x="-250.00" y="0.00" incLanes="J12W_0" intLanes="" shape="-250.00,0.00 -250.00,3.20 -250.00,0.00"/>

    <junction id=":J1_6_0" type="internal" x="3.20" y="0.96" incLanes=":J1_1_0 W2J1_0" intLanes=":J1_3_0 :J1_4_0 :J1_5_0"/>
    <junction id=":J2_6_0" type="internal" x="296.80" y="-0.96" incLanes=":J2_5_0 J32J2_0" intLanes=":J2_1_0 :J2_2_0 :J2_3_0"/>
    <junction id=":J3_6_0" type="internal" x="603.20" y="0.96" incLanes=":J3_1_0 J22J3_0" intLanes=":J3_3_0 :J3_4_0 :J3_5_0"/>

    <connection from="E2J3" to="J32J2" fromLane="0" toLane="0" via=":J3_0_0" tl="J3" linkIndex="0" dir="s" state="O"/>
    <connection from="E2J3" to="J32S3" fromLane="0" toLane="0" via=":J3_1_0" tl="J3" linkIndex="1" dir="l" state="o"/>
    <connection from="J12J2" to="J22J3" fromLane="0" toLane="0" via=":J2_4_0" tl="J2" linkIndex="4" dir="s" state="O"/>
    <connection from="J12J2" to="J22N2" fromLane="0" toLane="0" via=":J2_5_0" tl="J2" linkIndex="5" dir="l" state="o"/>
    <connection from="J22J1" to="J12W" fromLane="0" toLane="0" via=":J1_0_0" tl="J1" linkIndex="0" dir="s" state="O"/>
    <connection from="J22J1" to="J12S1" fromLane="0" toLane="0" via=":J1_1_0" tl="J1" linkIndex="1" dir="l" state="o"/>
    <connection from="J22J3" to="J32S3" fromLane="0" toLane="0" via=":J3_4_0" tl="J3" linkIndex="4" dir="r" state="O"/>
    <connection from="J22J3" to="J32E" fromLane="0" toLane="0" via=":J3_5_0" tl="J3" linkIndex="5" dir="s" state="O"/>
    <connection from="J32J2" to="J22N2" fromLane="0" toLane="0" via=":J2_2_0" tl="J2" linkIndex="2" dir="r" state="O"/>
    <connection from="J32J2" to="J22J1" fromLane="0" toLane="0" via=":J2_3_0" tl="J2" linkIndex="3" dir="s" state="O"/>
    <connection from="N22J2" to="J22J1" fromLane="0" toLane="0" via=":J2_0_0" tl="J2" linkIndex="0" dir="r" state="o"/>
    <connection from="N22J2" to="J22J3" fromLane="0" toLane="0" via=":J2_1_0" tl="J2" linkIndex="1" dir="l" state="o"/>
    <connection from="S12J1" to="J12J2" fromLane="0" toLane="0" via=":J1_2_0" tl="J1" linkIndex="2" dir="r" state="o"/>
    <connection from="S12J1" to="J12W" fromLane="0" toLane="0" via=":J1_3_0" tl="J1" linkIndex="3" dir="l" state="o"/>
    <connection from="S32J3" to="J32E" fromLane="0" toLane="0" via=":J3_2_0" tl="J3" linkIndex="2" dir="r" state="o"/>
    <connection from="S32J3" to="J32J2" fromLane="0" toLane="0" via=":J3_3_0" tl="J3" linkIndex="3" dir="l" state="o"/>
    <connection from="W2J1" to="J12S1" fromLane="0" toLane="0" via=":J1_4_0" tl="J1" linkIndex="4" dir="r" state="O"/>
    <connection from="W2J1" to="J12J2" fromLane="0" toLane="0" via=":J1_5_0" tl="J1" linkIndex="5" dir="s" state="O"/>

    <connection from=":J1_0" to="J12W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J1_1" to="J12S1" fromLane="0" toLane="0" via=":J1_6_0" dir="l" state="m"/>
    <connection from=":J1_6" to="J12S1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J1_2" to="J12J2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J1_3" to="J12W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J1_4" to="J12S1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J1_5" to="J12J2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J2_0" to="J22J1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J2_1" to="J22J3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J2_2" to="J22N2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J2_3" to="J22J1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J2_4" to="J22J3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J2_5" to="J22N2" fromLane="0" toLane="0" via=":J2_6_0" dir="l" state="m"/>
    <connection from=":J2_6" to="J22N2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J3_0" to="J32J2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J3_1" to="J32S3" fromLane="0" toLane="0" via=":J3_6_0" dir="l" state="m"/>
    <connection from=":J3_6" to="J32S3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J3_2" to="J32E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J3_3" to="J32J2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J3_4" to="J32S3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J3_5" to="J32E" fromLane="0" toLane="0" dir="s" state="M"/>

</net>

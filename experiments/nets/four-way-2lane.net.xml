<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T20:26:15.151255+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="four-way-2lane.nod.xml"/>
        <edge-files value="four-way-2lane.edg.xml"/>
    </input>

    <output>
        <output-file value="four-way-2lane.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-300.00,-260.00,300.00,250.00" origBoundary="-300.00,-260.00,300.00,250.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="7.03" length="10.07" shape="-0.74,10.77 -1.34,8.16 -2.66,6.29 -4.69,5.17 -7.45,4.80"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="11.11" length="21.27" shape="-0.74,10.77 -2.00,-10.46"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="8.54" length="17.31" shape="-0.74,10.77 -0.59,5.36 0.88,1.49 3.65,-0.83 7.72,-1.60"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="6.34" length="9.04" shape="7.72,4.80 5.24,5.16 3.54,6.23 2.60,8.01 2.45,10.51"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="13.89" length="15.17" shape="7.72,4.80 -7.45,4.80"/>
        <lane id=":C_4_1" index="1" speed="13.89" length="15.17" shape="7.72,1.60 -7.45,1.60"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="8.94" length="3.94" shape="7.72,1.60 3.85,0.89"/>
    </edge>
    <edge id=":C_14" function="internal">
        <lane id=":C_14_0" index="0" speed="8.94" length="13.50" shape="3.85,0.89 3.64,0.85 0.66,-1.41 -1.22,-5.18 -2.00,-10.46"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="6.86" length="9.86" shape="1.19,-10.58 1.69,-8.05 2.94,-6.25 4.95,-5.16 7.72,-4.80"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="11.11" length="21.13" shape="1.19,-10.58 2.45,10.51"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="8.61" length="17.07" shape="1.19,-10.58 0.83,-5.25 -0.73,-1.45 -3.49,0.84 -7.45,1.60"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="6.42" length="9.03" shape="-7.45,-4.80 -4.98,-5.15 -3.26,-6.21 -2.26,-7.98 -2.00,-10.46"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="13.89" length="15.17" shape="-7.45,-4.80 7.72,-4.80"/>
        <lane id=":C_11_1" index="1" speed="13.89" length="15.17" shape="-7.45,-1.60 7.72,-1.60"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="9.08" length="3.82" shape="-7.45,-1.60 -3.70,-0.88"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" speed="9.08" length="13.62" shape="-3.70,-0.88 -3.48,-0.84 -0.51,1.43 1.46,5.21 2.45,10.51"/>
    </edge>

    <edge id="CE" from="C" to="E" priority="3">
        <lane id="CE_0" index="0" speed="13.89" length="292.28" shape="7.72,-4.80 300.00,-4.80"/>
        <lane id="CE_1" index="1" speed="13.89" length="292.28" shape="7.72,-1.60 300.00,-1.60"/>
    </edge>
    <edge id="CN" from="C" to="N" priority="1">
        <lane id="CN_0" index="0" speed="11.11" length="240.12" shape="2.45,10.51 21.59,249.87"/>
    </edge>
    <edge id="CS" from="C" to="S" priority="1">
        <lane id="CS_0" index="0" speed="11.11" length="249.66" shape="-2.00,-10.46 -11.60,-259.94"/>
    </edge>
    <edge id="CW" from="C" to="W" priority="3">
        <lane id="CW_0" index="0" speed="13.89" length="292.55" shape="-7.45,4.80 -300.00,4.80"/>
        <lane id="CW_1" index="1" speed="13.89" length="292.55" shape="-7.45,1.60 -300.00,1.60"/>
    </edge>
    <edge id="EC" from="E" to="C" priority="3">
        <lane id="EC_0" index="0" speed="13.89" length="292.28" shape="300.00,4.80 7.72,4.80"/>
        <lane id="EC_1" index="1" speed="13.89" length="292.28" shape="300.00,1.60 7.72,1.60"/>
    </edge>
    <edge id="NC" from="N" to="C" priority="1">
        <lane id="NC_0" index="0" speed="11.11" length="240.12" shape="18.41,250.13 -0.74,10.77"/>
    </edge>
    <edge id="SC" from="S" to="C" priority="1">
        <lane id="SC_0" index="0" speed="11.11" length="249.66" shape="-8.40,-260.06 1.19,-10.58"/>
    </edge>
    <edge id="WC" from="W" to="C" priority="3">
        <lane id="WC_0" index="0" speed="13.89" length="292.55" shape="-300.00,-4.80 -7.45,-4.80"/>
        <lane id="WC_1" index="1" speed="13.89" length="292.55" shape="-300.00,-1.60 -7.45,-1.60"/>
    </edge>

    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="NC_0 EC_0 EC_1 SC_0 WC_0 WC_1" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_4_1 :C_14_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_11_1 :C_15_0" shape="-2.34,10.90 4.04,10.39 4.31,8.17 4.80,7.40 5.54,6.84 6.51,6.51 7.72,6.40 7.72,-6.40 5.06,-6.87 4.11,-7.46 3.41,-8.29 2.98,-9.35 2.79,-10.64 -3.60,-10.40 -3.96,-8.18 -4.49,-7.40 -5.24,-6.84 -6.23,-6.51 -7.45,-6.40 -7.45,6.40 -4.77,6.90 -3.80,7.52 -3.07,8.40 -2.58,9.52">
        <request index="0"  response="00000000110000" foes="00000000110000" cont="0"/>
        <request index="1"  response="11110001110000" foes="11111001110000" cont="0"/>
        <request index="2"  response="11100101110000" foes="11100101110000" cont="0"/>
        <request index="3"  response="00000000000000" foes="10000100000000" cont="0"/>
        <request index="4"  response="00000000000000" foes="10001100000111" cont="0"/>
        <request index="5"  response="00000000000000" foes="10001100000111" cont="0"/>
        <request index="6"  response="01110000000000" foes="01111100000110" cont="1"/>
        <request index="7"  response="01100000000000" foes="01100000000000" cont="0"/>
        <request index="8"  response="11100001111000" foes="11100001111100" cont="0"/>
        <request index="9"  response="11100001110010" foes="11100001110010" cont="0"/>
        <request index="10" response="00000000000000" foes="00000001000010" cont="0"/>
        <request index="11" response="00000000000000" foes="00001111000110" cont="0"/>
        <request index="12" response="00000000000000" foes="00001111000110" cont="0"/>
        <request index="13" response="00000000111000" foes="00001100111110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="300.00" y="0.00" incLanes="CE_0 CE_1" intLanes="" shape="300.00,0.00 300.00,-6.40 300.00,0.00"/>
    <junction id="N" type="dead_end" x="20.00" y="250.00" incLanes="CN_0" intLanes="" shape="20.00,250.00 23.19,249.74 20.00,250.00"/>
    <junction id="S" type="dead_end" x="-10.00" y="-260.00" incLanes="CS_0" intLanes="" shape="-10.00,-260.00 -13.20,-259.88 -10.00,-260.00"/>
    <junction id="W" type="dead_end" x="-300.00" y="0.00" incLanes="CW_0 CW_1" intLanes="" shape="-300.00,0.00 -300.00,6.40 -300.00,0.00"/>

    <junction id=":C_14_0" type="internal" x="3.85" y="0.89" incLanes=":C_6_0 WC_0 WC_1" intLanes=":C_1_0 :C_2_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_11_1"/>
    <junction id=":C_15_0" type="internal" x="-3.70" y="-0.88" incLanes=":C_13_0 EC_0 EC_1" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_4_1 :C_8_0 :C_9_0"/>

    <connection from="EC" to="CN" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="M"/>
    <connection from="EC" to="CW" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="M"/>
    <connection from="EC" to="CW" fromLane="1" toLane="1" via=":C_4_1" dir="s" state="M"/>
    <connection from="EC" to="CS" fromLane="1" toLane="0" via=":C_6_0" dir="l" state="m"/>
    <connection from="NC" to="CW" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="m"/>
    <connection from="NC" to="CS" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="m"/>
    <connection from="NC" to="CE" fromLane="0" toLane="1" via=":C_2_0" dir="l" state="m"/>
    <connection from="SC" to="CE" fromLane="0" toLane="0" via=":C_7_0" dir="r" state="m"/>
    <connection from="SC" to="CN" fromLane="0" toLane="0" via=":C_8_0" dir="s" state="m"/>
    <connection from="SC" to="CW" fromLane="0" toLane="1" via=":C_9_0" dir="l" state="m"/>
    <connection from="WC" to="CS" fromLane="0" toLane="0" via=":C_10_0" dir="r" state="M"/>
    <connection from="WC" to="CE" fromLane="0" toLane="0" via=":C_11_0" dir="s" state="M"/>
    <connection from="WC" to="CE" fromLane="1" toLane="1" via=":C_11_1" dir="s" state="M"/>
    <connection from="WC" to="CN" fromLane="1" toLane="0" via=":C_13_0" dir="l" state="m"/>

    <connection from=":C_0" to="CW" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="CS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="CE" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_3" to="CN" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="CW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_4" to="CW" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_6" to="CS" fromLane="0" toLane="0" via=":C_14_0" dir="l" state="m"/>
    <connection from=":C_14" to="CS" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_7" to="CE" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_8" to="CN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_9" to="CW" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_10" to="CS" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_11" to="CE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="CE" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_13" to="CN" fromLane="0" toLane="0" via=":C_15_0" dir="l" state="m"/>
    <connection from=":C_15" to="CN" fromLane="0" toLane="0" dir="l" state="M"/>

</net>

<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-14T20:26:15.439692+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="pair-skewed.nod.xml"/>
        <edge-files value="pair-skewed.edg.xml"/>
    </input>

    <output>
        <output-file value="pair-skewed.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-280.00,-250.00,540.00,250.00" origBoundary="-280.00,-250.00,540.00,250.00" projParameter="!"/>

    <edge id=":A_0" function="internal">
        <lane id=":A_0_0" index="0" speed="6.51" length="9.03" shape="-1.60,7.20 -1.95,4.75 -3.00,3.00 -4.75,1.95 -7.20,1.60"/>
    </edge>
    <edge id=":A_1" function="internal">
        <lane id=":A_1_0" index="0" speed="11.11" length="14.69" shape="-1.60,7.20 -1.15,-7.48"/>
    </edge>
    <edge id=":A_2" function="internal">
        <lane id=":A_2_0" index="0" speed="8.04" length="14.35" shape="-1.60,7.20 -1.04,3.35 0.65,0.60 3.46,-1.05 7.40,-1.60"/>
    </edge>
    <edge id=":A_3" function="internal">
        <lane id=":A_3_0" index="0" speed="6.56" length="9.19" shape="7.40,1.60 4.86,1.95 3.05,3.00 1.96,4.75 1.60,7.20"/>
    </edge>
    <edge id=":A_4" function="internal">
        <lane id=":A_4_0" index="0" speed="13.89" length="14.60" shape="7.40,1.60 -7.20,1.60"/>
    </edge>
    <edge id=":A_5" function="internal">
        <lane id=":A_5_0" index="0" speed="7.90" length="4.12" shape="7.40,1.60 3.45,1.03 3.34,0.96"/>
    </edge>
    <edge id=":A_12" function="internal">
        <lane id=":A_12_0" index="0" speed="7.90" length="10.31" shape="3.34,0.96 0.71,-0.67 -0.82,-3.51 -1.15,-7.48"/>
    </edge>
    <edge id=":A_6" function="internal">
        <lane id=":A_6_0" index="0" speed="6.38" length="9.04" shape="2.04,-7.29 2.25,-4.80 3.21,-3.02 4.93,-1.96 7.40,-1.60"/>
    </edge>
    <edge id=":A_7" function="internal">
        <lane id=":A_7_0" index="0" speed="11.11" length="14.50" shape="2.04,-7.29 1.60,7.20"/>
    </edge>
    <edge id=":A_8" function="internal">
        <lane id=":A_8_0" index="0" speed="8.24" length="14.43" shape="2.04,-7.29 1.26,-3.40 -0.54,-0.62 -3.36,1.04 -7.20,1.60"/>
    </edge>
    <edge id=":A_9" function="internal">
        <lane id=":A_9_0" index="0" speed="6.80" length="9.49" shape="-7.20,-1.60 -4.69,-1.97 -2.84,-3.07 -1.66,-4.91 -1.15,-7.48"/>
    </edge>
    <edge id=":A_10" function="internal">
        <lane id=":A_10_0" index="0" speed="13.89" length="14.60" shape="-7.20,-1.60 7.40,-1.60"/>
    </edge>
    <edge id=":A_11" function="internal">
        <lane id=":A_11_0" index="0" speed="8.00" length="4.07" shape="-7.20,-1.60 -3.35,-1.05 -3.20,-0.96"/>
    </edge>
    <edge id=":A_13" function="internal">
        <lane id=":A_13_0" index="0" speed="8.00" length="10.13" shape="-3.20,-0.96 -0.60,0.60 1.05,3.35 1.60,7.20"/>
    </edge>
    <edge id=":B_0" function="internal">
        <lane id=":B_0_0" index="0" speed="13.89" length="15.49" shape="269.69,1.60 254.20,1.60"/>
    </edge>
    <edge id=":B_1" function="internal">
        <lane id=":B_1_0" index="0" speed="7.40" length="5.00" shape="269.69,1.60 264.73,0.95"/>
    </edge>
    <edge id=":B_6" function="internal">
        <lane id=":B_6_0" index="0" speed="7.40" length="11.97" shape="264.73,0.95 264.61,0.93 261.92,-1.08 261.60,-4.43 263.67,-9.11"/>
    </edge>
    <edge id=":B_2" function="internal">
        <lane id=":B_2_0" index="0" speed="5.64" length="9.27" shape="266.41,-7.45 265.28,-4.89 265.45,-3.06 266.92,-1.97 269.69,-1.60"/>
    </edge>
    <edge id=":B_3" function="internal">
        <lane id=":B_3_0" index="0" speed="10.90" length="15.85" shape="266.41,-7.45 263.58,-3.49 260.60,-0.66 257.48,1.03 254.20,1.60"/>
    </edge>
    <edge id=":B_4" function="internal">
        <lane id=":B_4_0" index="0" speed="9.76" length="12.58" shape="254.20,-1.60 256.63,-2.07 259.02,-3.48 261.37,-5.83 263.67,-9.11"/>
    </edge>
    <edge id=":B_5" function="internal">
        <lane id=":B_5_0" index="0" speed="13.89" length="15.49" shape="254.20,-1.60 269.69,-1.60"/>
    </edge>

    <edge id="AAN" from="A" to="AN" priority="1">
        <lane id="AAN_0" index="0" speed="11.11" length="242.80" shape="1.60,7.20 1.60,250.00"/>
    </edge>
    <edge id="AAS" from="A" to="AS" priority="1">
        <lane id="AAS_0" index="0" speed="11.11" length="243.05" shape="-1.15,-7.48 13.40,-250.10"/>
    </edge>
    <edge id="AB" from="A" to="B" priority="2">
        <lane id="AB_0" index="0" speed="13.89" length="246.80" shape="7.40,-1.60 254.20,-1.60"/>
    </edge>
    <edge id="ANA" from="AN" to="A" priority="1">
        <lane id="ANA_0" index="0" speed="11.11" length="242.80" shape="-1.60,250.00 -1.60,7.20"/>
    </edge>
    <edge id="ASA" from="AS" to="A" priority="1">
        <lane id="ASA_0" index="0" speed="11.11" length="243.05" shape="16.60,-249.90 2.04,-7.29"/>
    </edge>
    <edge id="AW" from="A" to="W" priority="2">
        <lane id="AW_0" index="0" speed="13.89" length="272.80" shape="-7.20,1.60 -280.00,1.60"/>
    </edge>
    <edge id="BA" from="B" to="A" priority="2">
        <lane id="BA_0" index="0" speed="13.89" length="246.80" shape="254.20,1.60 7.40,1.60"/>
    </edge>
    <edge id="BBS" from="B" to="BS" priority="1">
        <lane id="BBS_0" index="0" speed="11.11" length="259.56" shape="263.67,-9.11 398.63,-230.83"/>
    </edge>
    <edge id="BE" from="B" to="E" priority="2">
        <lane id="BE_0" index="0" speed="13.89" length="270.31" shape="269.69,-1.60 540.00,-1.60"/>
    </edge>
    <edge id="BSB" from="BS" to="B" priority="1">
        <lane id="BSB_0" index="0" speed="11.11" length="259.56" shape="401.37,-229.17 266.41,-7.45"/>
    </edge>
    <edge id="EB" from="E" to="B" priority="2">
        <lane id="EB_0" index="0" speed="13.89" length="270.31" shape="540.00,1.60 269.69,1.60"/>
    </edge>
    <edge id="WA" from="W" to="A" priority="2">
        <lane id="WA_0" index="0" speed="13.89" length="272.80" shape="-280.00,-1.60 -7.20,-1.60"/>
    </edge>

    <junction id="A" type="priority" x="0.00" y="0.00" incLanes="ANA_0 BA_0 ASA_0 WA_0" intLanes=":A_0_0 :A_1_0 :A_2_0 :A_3_0 :A_4_0 :A_12_0 :A_6_0 :A_7_0 :A_8_0 :A_9_0 :A_10_0 :A_13_0" shape="-3.20,7.20 3.20,7.20 3.67,4.98 4.25,4.20 5.07,3.64 6.12,3.31 7.40,3.20 7.40,-3.20 5.20,-3.64 4.46,-4.20 3.95,-4.97 3.68,-5.97 3.64,-7.19 -2.75,-7.58 -3.36,-5.14 -3.99,-4.29 -4.85,-3.69 -5.91,-3.32 -7.20,-3.20 -7.20,3.20 -4.98,3.64 -4.20,4.20 -3.64,4.98 -3.31,5.98">
        <request index="0"  response="000000010000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000110000" foes="111100110000" cont="0"/>
        <request index="2"  response="110111110000" foes="110111110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000000" foes="100110000111" cont="0"/>
        <request index="5"  response="111000000000" foes="111110000110" cont="1"/>
        <request index="6"  response="010000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="110000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="110000110011" foes="110000110111" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000000000000" foes="000111100110" cont="0"/>
        <request index="11" response="000000011000" foes="000110111110" cont="1"/>
    </junction>
    <junction id="AN" type="dead_end" x="0.00" y="250.00" incLanes="AAN_0" intLanes="" shape="0.00,250.00 3.20,250.00 0.00,250.00"/>
    <junction id="AS" type="dead_end" x="15.00" y="-250.00" incLanes="AAS_0" intLanes="" shape="15.00,-250.00 11.81,-250.19 15.00,-250.00"/>
    <junction id="B" type="priority" x="260.00" y="0.00" incLanes="EB_0 BSB_0 AB_0" intLanes=":B_0_0 :B_6_0 :B_2_0 :B_3_0 :B_4_0 :B_5_0" shape="269.69,3.20 269.69,-3.20 267.70,-3.58 267.21,-4.05 267.06,-4.72 267.25,-5.57 267.77,-6.62 262.31,-9.94 260.94,-7.88 259.58,-6.20 258.23,-4.89 256.88,-3.95 255.54,-3.39 254.20,-3.20 254.20,3.20">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="BS" type="dead_end" x="400.00" y="-230.00" incLanes="BBS_0" intLanes="" shape="400.00,-230.00 397.27,-231.66 400.00,-230.00"/>
    <junction id="E" type="dead_end" x="540.00" y="0.00" incLanes="BE_0" intLanes="" shape="540.00,0.00 540.00,-3.20 540.00,0.00"/>
    <junction id="W" type="dead_end" x="-280.00" y="0.00" incLanes="AW_0" intLanes="" shape="-280.00,0.00 -280.00,3.20 -280.00,0.00"/>

    <junction id=":A_12_0" type="internal" x="3.34" y="0.96" incLanes=":A_5_0 WA_0" intLanes=":A_1_0 :A_2_0 :A_7_0 :A_8_0 :A_9_0 :A_10_0"/>
    <junction id=":A_13_0" type="internal" x="-3.20" y="-0.96" incLanes=":A_11_0 BA_0" intLanes=":A_1_0 :A_2_0 :A_3_0 :A_4_0 :A_7_0 :A_8_0"/>
    <junction id=":B_6_0" type="internal" x="264.73" y="0.95" incLanes=":B_1_0 AB_0" intLanes=":B_3_0 :B_4_0 :B_5_0"/>

    <connection from="AB" to="BBS" fromLane="0" toLane="0" via=":B_4_0" dir="r" state="M"/>
    <connection from="AB" to="BE" fromLane="0" toLane="0" via=":B_5_0" dir="s" state="M"/>
    <connection from="ANA" to="AW" fromLane="0" toLane="0" via=":A_0_0" dir="r" state="m"/>
    <connection from="ANA" to="AAS" fromLane="0" toLane="0" via=":A_1_0" dir="s" state="m"/>
    <connection from="ANA" to="AB" fromLane="0" toLane="0" via=":A_2_0" dir="l" state="m"/>
    <connection from="ASA" to="AB" fromLane="0" toLane="0" via=":A_6_0" dir="r" state="m"/>
    <connection from="ASA" to="AAN" fromLane="0" toLane="0" via=":A_7_0" dir="s" state="m"/>
    <connection from="ASA" to="AW" fromLane="0" toLane="0" via=":A_8_0" dir="l" state="m"/>
    <connection from="BA" to="AAN" fromLane="0" toLane="0" via=":A_3_0" dir="r" state="M"/>
    <connection from="BA" to="AW" fromLane="0" toLane="0" via=":A_4_0" dir="s" state="M"/>
    <connection from="BA" to="AAS" fromLane="0" toLane="0" via=":A_5_0" dir="l" state="m"/>
    <connection from="BSB" to="BE" fromLane="0" toLane="0" via=":B_2_0" dir="r" state="m"/>
    <connection from="BSB" to="BA" fromLane="0" toLane="0" via=":B_3_0" dir="l" state="m"/>
    <connection from="EB" to="BA" fromLane="0" toLane="0" via=":B_0_0" dir="s" state="M"/>
    <connection from="EB" to="BBS" fromLane="0" toLane="0" via=":B_1_0" dir="l" state="m"/>
    <connection from="WA" to="AAS" fromLane="0" toLane="0" via=":A_9_0" dir="r" state="M"/>
    <connection from="WA" to="AB" fromLane="0" toLane="0" via=":A_10_0" dir="s" state="M"/>
    <connection from="WA" to="AAN" fromLane="0" toLane="0" via=":A_11_0" dir="l" state="m"/>

    <connection from=":A_0" to="AW" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A_1" to="AAS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A_2" to="AB" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A_3" to="AAN" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A_4" to="AW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A_5" to="AAS" fromLane="0" toLane="0" via=":A_12_0" dir="l" state="m"/>
    <connection from=":A_12" to="AAS" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A_6" to="AB" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A_7" to="AAN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A_8" to="AW" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A_9" to="AAS" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A_10" to="AB" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A_11" to="AAN" fromLane="0" toLane="0" via=":A_13_0" dir="l" state="m"/>
    <connection from=":A_13" to="AAN" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B_0" to="BA" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B_1" to="BBS" fromLane="0" toLane="0" via=":B_6_0" dir="l" state="m"/>
    <connection from=":B_6" to="BBS" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B_2" to="BE" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B_3" to="BA" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B_4" to="BBS" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B_5" to="BE" fromLane="0" toLane="0" dir="s" state="M"/>

</net>

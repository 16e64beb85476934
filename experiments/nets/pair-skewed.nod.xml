<?xml version="1.0" encoding="UTF-8"?>
<!-- Held out of all training and tuning: two junctions 260 m apart on a priority road, a
     four-way (A) and a T whose side road meets the main road at about 60 degrees (B). -->
<nodes>
    <node id="A" x="0.0" y="0.0" type="priority"/>
    <node id="B" x="260.0" y="0.0" type="priority"/>
    <node id="W" x="-280.0" y="0.0" type="priority"/>
    <node id="E" x="540.0" y="0.0" type="priority"/>
    <node id="AN" x="0.0" y="250.0" type="priority"/>
    <node id="AS" x="15.0" y="-250.0" type="priority"/>
    <node id="BS" x="400.0" y="-230.0" type="priority"/>
</nodes>

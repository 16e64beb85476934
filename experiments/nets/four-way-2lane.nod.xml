<?xml version="1.0" encoding="UTF-8"?>
<!-- Held out of all training and tuning: a four-way whose main road (W-E) has two lanes. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority"/>
    <node id="W" x="-300.0" y="0.0" type="priority"/>
    <node id="E" x="300.0" y="0.0" type="priority"/>
    <node id="N" x="20.0" y="250.0" type="priority"/>
    <node id="S" x="-10.0" y="-260.0" type="priority"/>
</nodes>

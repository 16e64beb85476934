<?xml version="1.0" encoding="UTF-8"?>
<!-- t3: the paper's three-way T junction (Fig. 2). Main road W-E, side road from S. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority"/>
    <node id="W" x="-250.0" y="0.0" type="priority"/>
    <node id="E" x="250.0" y="0.0" type="priority"/>
    <node id="S" x="0.0" y="-250.0" type="priority"/>
</nodes>

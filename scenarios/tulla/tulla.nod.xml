<?xml version="1.0" encoding="UTF-8"?>
<!-- tulla: Tullastrasse (N-S, priority) x Hans-Bunte-Strasse (from E, yields), Freiburg.
     The southbound approach from N forks at F, 65 m before the junction centre, into a
     through lane and a left-turn pocket towards E. -->
<nodes>
    <node id="C" x="0.0" y="0.0" type="priority"/>
    <node id="N" x="0.0" y="250.0" type="priority"/>
    <node id="F" x="0.0" y="65.0" type="priority"/>
    <node id="S" x="0.0" y="-250.0" type="priority"/>
    <node id="E" x="250.0" y="0.0" type="priority"/>
</nodes>

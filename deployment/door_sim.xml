<?xml version="1.0" encoding="UTF-8"?>
<!-- The door experiment in one process, for lockstep runs: the KRC emulator (lwr_sim.xml) and the
     research controller (lwr_controller.xml), talking FRI 1.0 over loopback UDP. The task layer
     (python/safedoor/door_task.py) writes TrajectoryGenerator.command every task period. -->
<properties>
  <simple name="Include" type="string"><value>lwr_sim.xml</value></simple>
  <simple name="Include" type="string"><value>lwr_controller.xml</value></simple>
</properties>

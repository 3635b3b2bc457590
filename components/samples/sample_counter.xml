<?xml version="1.0" encoding="UTF-8"?>
<!-- The runtime's sample deployment: a 1 kHz counter whose count feeds an adder run as its slave,
     and an event-driven adder woken by the first adder's sum. Counter and Adder are sample components
     (components/samples), test equipment registered only by this Import of their module. -->
<properties>
  <simple name="Import" type="string"><value>safedoor_samples</value></simple>

  <struct name="sums" type="ConnPolicy">
    <simple name="type" type="short"><value>2</value></simple>
    <simple name="size" type="short"><value>16</value></simple>
  </struct>

  <struct name="Counter" type="Counter">
    <struct name="Activity" type="PeriodicActivity">
      <simple name="Period" type="double"><value>0.001</value></simple>
      <simple name="Priority" type="short"><value>80</value></simple>
      <simple name="Scheduler" type="string"><value>ORO_SCHED_RT</value></simple>
    </struct>
    <simple name="AutoConf" type="boolean"><value>1</value></simple>
    <simple name="AutoStart" type="boolean"><value>1</value></simple>
    <struct name="Properties" type="PropertyBag">
      <simple name="step" type="long"><value>1</value></simple>
      <struct name="direction" type="array">
        <simple name="Element0" type="double"><value>0</value></simple>
        <simple name="Element1" type="double"><value>0</value></simple>
        <simple name="Element2" type="double"><value>1</value></simple>
      </struct>
    </struct>
    <struct name="Ports" type="PropertyBag">
      <simple name="count" type="string"><value>count</value></simple>
      <simple name="vector" type="string"><value>count_vector</value></simple>
    </struct>
  </struct>

  <struct name="Doubler" type="Adder">
    <struct name="Activity" type="SlaveActivity">
      <simple name="Master" type="string"><value>Counter</value></simple>
    </struct>
    <simple name="AutoConf" type="boolean"><value>1</value></simple>
    <simple name="AutoStart" type="boolean"><value>1</value></simple>
    <struct name="Properties" type="PropertyBag">
      <simple name="gain" type="double"><value>2.0</value></simple>
    </struct>
    <struct name="Ports" type="PropertyBag">
      <simple name="a" type="string"><value>count</value></simple>
      <simple name="vector_in" type="string"><value>count_vector</value></simple>
      <simple name="sum" type="string"><value>sums</value></simple>
    </struct>
  </struct>

  <struct name="Listener" type="Adder">
    <struct name="Activity" type="EventDrivenActivity">
      <simple name="Timeout" type="double"><value>0.5</value></simple>
    </struct>
    <simple name="AutoConf" type="boolean"><value>1</value></simple>
    <simple name="AutoStart" type="boolean"><value>1</value></simple>
    <struct name="Ports" type="PropertyBag">
      <simple name="a" type="string"><value>sums</value></simple>
    </struct>
  </struct>
</properties>

<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE properties SYSTEM "cpf.dtd">
<!-- A deployment as an Orocos user brings one, after the RCPRG lab's lwr_bringup/lwr.xml (2013): module
     Imports and a Path first, then ConnPolicy structs with transport and name_id, RTT 2 type names (int,
     uint, bool) beside RTT 1's (short, long, boolean), and an RTT 1 NonPeriodicActivity for the FRI
     component. The components are this project's: the FRI link and the impedance chain clocked by it,
     with a diagnostics supervisor. Where the lab's file streams to ROS topics (transport 3), these
     connections stay in-process (transport 0), the only transport here. test_deployment_files.py loads it. -->
<properties>
  <simple name="Path" type="string"><value>/opt/orocos/lib/orocos</value></simple>
  <simple name="Import" type="string"><value>lwr_fri</value></simple>
  <simple name="Import" type="string"><value>lwr_impedance_controller</value></simple>

  <!-- The measured wrench, once named after its ROS topic; here the name_id names nothing. -->
  <struct name="est_ext_tcp_ft" type="ConnPolicy">
    <simple name="type" type="int"><value>0</value></simple>
    <simple name="size" type="int"><value>1</value></simple>
    <simple name="transport" type="int"><value>0</value></simple>
    <simple name="name_id" type="string"><value>/lwr/estimated_tcp_wrench</value></simple>
  </struct>

  <!-- Diagnostics reads every 1 ms sample each 50 ms. -->
  <struct name="tool_wrench" type="ConnPolicy">
    <simple name="type" type="short"><value>2</value></simple>
    <simple name="size" type="uint"><value>128</value></simple>
  </struct>
  <struct name="tool_twist" type="ConnPolicy">
    <simple name="type" type="string"><value>CIRCULAR_BUFFER</value></simple>
    <simple name="size" type="ulong"><value>128</value></simple>
    <simple name="transport" type="short"><value>0</value></simple>
  </struct>

  <struct name="FRI" type="FRIComponent">
    <struct name="Activity" type="NonPeriodicActivity">
      <simple name="Priority" type="int"><value>5</value></simple>
      <simple name="Scheduler" type="string"><value>ORO_SCHED_RT</value></simple>
      <simple name="Timeout" type="double"><value>0.1</value></simple>
    </struct>
    <simple name="AutoConf" type="bool"><value>1</value></simple>
    <simple name="AutoStart" type="bool"><value>true</value></simple>
    <struct name="Properties" type="PropertyBag">
      <simple name="local_host" type="string"><value>127.0.0.1</value></simple>
      <simple name="local_port" type="int"><description>where the KRC sends to</description><value>49938</value></simple>
      <simple name="krc_port" type="uint"><value>0</value></simple>
    </struct>
    <struct name="Ports" type="PropertyBag">
      <simple name="msrJntPos" type="string"><value>msr_jnt_pos</value></simple>
      <simple name="msrCartPos" type="string"><value>msr_cart_pos</value></simple>
      <simple name="jacobian" type="string"><value>jacobian</value></simple>
      <simple name="estExtTcpFT" type="string"><value>est_ext_tcp_ft</value></simple>
      <simple name="friStatus" type="string"><value>fri_status</value></simple>
      <simple name="cmdJntPos" type="string"><value>cmd_jnt_pos</value></simple>
      <simple name="cmdJntTrq" type="string"><value>cmd_jnt_trq</value></simple>
      <simple name="cmdJntStiff" type="string"><value>cmd_jnt_stiff</value></simple>
      <simple name="cmdJntDamp" type="string"><value>cmd_jnt_damp</value></simple>
    </struct>
  </struct>

  <struct name="TrajectoryGenerator" type="TrajectoryGenerator">
    <struct name="Activity" type="SlaveActivity">
      <simple name="Master" type="string"><value>FRI</value></simple>
    </struct>
    <simple name="AutoConf" type="boolean"><value>1</value></simple>
    <simple name="AutoStart" type="boolean"><value>1</value></simple>
    <struct name="Properties" type="PropertyBag">
      <simple name="watchdog_s" type="double"><value>0.05</value></simple>
      <simple name="compliant_follow_measured" type="bool"><value>1</value></simple>
    </struct>
    <struct name="Ports" type="PropertyBag">
      <simple name="msrCartPos" type="string"><value>msr_cart_pos</value></simple>
      <simple name="setpoint" type="string"><value>setpoint</value></simple>
      <simple name="watchdogTripped" type="string"><value>watchdog</value></simple>
    </struct>
  </struct>

  <struct name="CartesianImpedance" type="CartesianImpedance">
    <struct name="Activity" type="SlaveActivity">
      <simple name="Master" type="string"><value>FRI</value></simple>
    </struct>
    <simple name="AutoConf" type="boolean"><value>1</value></simple>
    <simple name="AutoStart" type="boolean"><value>1</value></simple>
    <struct name="Ports" type="PropertyBag">
      <simple name="setpoint" type="string"><value>setpoint</value></simple>
      <simple name="msrJntPos" type="string"><value>msr_jnt_pos</value></simple>
      <simple name="jacobian" type="string"><value>jacobian</value></simple>
      <simple name="estExtTcpFT" type="string"><value>est_ext_tcp_ft</value></simple>
      <simple name="cmdJntPos" type="string"><value>cmd_jnt_pos</value></simple>
      <simple name="cmdJntTrq" type="string"><value>cmd_jnt_trq</value></simple>
      <simple name="cmdJntStiff" type="string"><value>cmd_jnt_stiff</value></simple>
      <simple name="cmdJntDamp" type="string"><value>cmd_jnt_damp</value></simple>
      <simple name="toolWrench" type="string"><value>tool_wrench</value></simple>
      <simple name="toolTwist" type="string"><value>tool_twist</value></simple>
      <simple name="saturatedCycles" type="string"><value>saturated_cycles</value></simple>
    </struct>
  </struct>

  <struct name="Diagnostics" type="Diagnostics">
    <struct name="Activity" type="PeriodicActivity">
      <simple name="Period" type="double"><value>0.05</value></simple>
      <simple name="Priority" type="short"><value>1</value></simple>
      <simple name="Scheduler" type="string"><value>ORO_SCHED_RT</value></simple>
    </struct>
    <simple name="AutoConf" type="boolean"><value>1</value></simple>
    <simple name="AutoStart" type="boolean"><value>1</value></simple>
    <struct name="Ports" type="PropertyBag">
      <simple name="friStatus" type="string"><value>fri_status</value></simple>
      <simple name="toolWrench" type="string"><value>tool_wrench</value></simple>
      <simple name="toolTwist" type="string"><value>tool_twist</value></simple>
      <simple name="saturatedCycles" type="string"><value>saturated_cycles</value></simple>
      <simple name="watchdogTripped" type="string"><value>watchdog</value></simple>
    </struct>
  </struct>
</properties>

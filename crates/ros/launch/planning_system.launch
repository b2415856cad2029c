<?xml version="1.0"?>
<!--
  ROSPlan's interfaced planning system with pddl-refine as its planner:
  knowledge base, problem interface, planner interface, plan parser and
  dispatcher. Launch it by path (it needs ROSPlan's packages on
  ROS_PACKAGE_PATH, i.e. a sourced ROSPlan workspace):

    roslaunch crates/ros/launch/planning_system.launch \
        domain_path:=$PWD/corpus/nao-kitchen/domain.pddl \
        problem_path:=$PWD/corpus/nao-kitchen/p01.pddl data_path:=/tmp/rosplan/

  data_path (ending in /) is created if absent.

  ROSPlan's default parser and dispatcher are the Esterel ones; the simple
  ones are the default here because our plans are sequential (each step
  starts after the previous one ends), which the simple dispatcher runs as
  is. docs/ROS.md says why, and how to pick the Esterel pair instead.
-->
<launch>
  <!-- the domain the knowledge base loads -->
  <arg name="domain_path" />
  <!-- an initial state loaded into the knowledge base at start (optional) -->
  <arg name="problem_path" default="" />
  <!-- where the problem interface writes problem.pddl and the planner plan.pddl
       (created if absent: without it ROSPlan writes no problem and every
       task ends without a plan) -->
  <arg name="data_path" />
  <!-- roslaunch runs no commands of its own, so the two nodes that write
       into data_path create it first; $0 "$@" is the node's own command -->
  <arg name="make_data_path" value="bash -c 'mkdir -p -- &quot;$(arg data_path)&quot; &amp;&amp; exec &quot;$0&quot; &quot;$@&quot;'" />
  <!-- the planner: DOMAIN and PROBLEM are replaced by the planner interface -->
  <arg name="planner_command" default="timeout 10 pddl-refine plan DOMAIN PROBLEM" />
  <!-- pddl_simple_plan_parser or pddl_esterel_plan_parser -->
  <arg name="plan_parser" default="pddl_simple_plan_parser" />
  <!-- pddl_simple_plan_dispatcher or pddl_esterel_plan_dispatcher -->
  <arg name="plan_dispatcher" default="pddl_simple_plan_dispatcher" />
  <!-- how far the Esterel dispatcher lets a happening stray past its planned
       time, as a fraction of that time; ROSPlan's default 0 makes it ask for a
       replan whenever an action ends a few milliseconds after its duration -->
  <arg name="action_timeout_fraction" default="0" />

  <node name="rosplan_knowledge_base" pkg="rosplan_knowledge_base" type="knowledgeBase" respawn="false" output="screen">
    <param name="domain_path" value="$(arg domain_path)" />
    <param name="problem_path" value="$(arg problem_path)" />
    <param name="use_unknowns" value="false" />
  </node>

  <node name="rosplan_problem_interface" pkg="rosplan_planning_system" type="problemInterface" respawn="false" output="screen"
        launch-prefix="$(arg make_data_path)">
    <param name="knowledge_base" value="rosplan_knowledge_base" />
    <param name="domain_path" value="$(arg domain_path)" />
    <param name="problem_path" value="$(arg data_path)problem.pddl" />
    <param name="problem_topic" value="problem_instance" />
    <param name="planning_language" value="PDDL" />
  </node>

  <node name="rosplan_planner_interface" pkg="rosplan_planning_system" type="popf_planner_interface" respawn="false" output="screen"
        launch-prefix="$(arg make_data_path)">
    <param name="use_problem_topic" value="true" />
    <param name="problem_topic" value="/rosplan_problem_interface/problem_instance" />
    <param name="planner_topic" value="planner_output" />
    <param name="domain_path" value="$(arg domain_path)" />
    <param name="problem_path" value="$(arg data_path)problem.pddl" />
    <param name="data_path" value="$(arg data_path)" />
    <param name="planner_command" value="$(arg planner_command)" />
  </node>

  <node name="rosplan_parsing_interface" pkg="rosplan_planning_system" type="$(arg plan_parser)" respawn="false" output="screen">
    <param name="knowledge_base" value="rosplan_knowledge_base" />
    <param name="planner_topic" value="/rosplan_planner_interface/planner_output" />
    <param name="plan_topic" value="complete_plan" />
  </node>

  <node name="rosplan_plan_dispatcher" pkg="rosplan_planning_system" type="$(arg plan_dispatcher)" respawn="false" output="screen">
    <param name="knowledge_base" value="rosplan_knowledge_base" />
    <param name="plan_topic" value="/rosplan_parsing_interface/complete_plan" />
    <param name="action_dispatch_topic" value="action_dispatch" />
    <param name="action_feedback_topic" value="action_feedback" />
    <param name="action_timeout_fraction" value="$(arg action_timeout_fraction)" />
  </node>
</launch>

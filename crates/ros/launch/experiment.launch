<?xml version="1.0"?>
<!--
  The paper's system on ROS: ROSPlan with pddl-refine as its planner
  (planning_system.launch), the simulated NAO (`pddl-refine ros nao`) and
  ADKRA (`pddl-refine ros adkra`), ready for the experiment's ROS mode
  (docs/ROS.md gives the commands). This folder's parent must be on
  ROS_PACKAGE_PATH: it is the `pddl_refine` package, whose
  nodes/pddl_refine_node runs the binary named by the `pddl_refine` argument.
  (An XML comment cannot hold two dashes in a row, hence no command lines.)
-->
<launch>
  <!-- where ROSPlan's problem interface and planner write their files (ends in /) -->
  <arg name="data_path" />
  <!-- where the ADKRA node writes the refined files and plans after a restart -->
  <arg name="out_dir" />
  <!-- the ADKRA node's store until a driver begins a scenario with its own -->
  <arg name="experience" default="$(arg out_dir)/experience.db" />
  <!-- the pddl-refine binary -->
  <arg name="pddl_refine" default="pddl-refine" />
  <arg name="domain_path" default="$(dirname)/../../../corpus/nao-kitchen/domain.pddl" />
  <arg name="problem_path" default="$(dirname)/../../../corpus/nao-kitchen/p01.pddl" />
  <arg name="planner_command" default="timeout 10 $(arg pddl_refine) plan DOMAIN PROBLEM" />

  <include file="$(dirname)/planning_system.launch">
    <arg name="domain_path" value="$(arg domain_path)" />
    <arg name="problem_path" value="$(arg problem_path)" />
    <arg name="data_path" value="$(arg data_path)" />
    <arg name="planner_command" value="$(arg planner_command)" />
  </include>

  <node name="nao_action_interface" pkg="pddl_refine" type="pddl_refine_node" output="screen"
        args="ros nao --name nao_action_interface --domain $(arg domain_path) --problem $(arg problem_path)">
    <env name="PDDL_REFINE" value="$(arg pddl_refine)" />
  </node>

  <!-- A refined domain restarts the knowledge base: the node kills the
       launch file's one (respawn is off) and runs a new one as its child. -->
  <node name="adkra" pkg="pddl_refine" type="pddl_refine_node" output="screen"
        args="ros adkra --name adkra --experience $(arg experience) --domain $(arg domain_path)
              --problem $(arg problem_path) --out-dir $(arg out_dir)
              --planner-command '$(arg planner_command)'
              --restart-knowledge-base 'rosnode kill /rosplan_knowledge_base; exec rosrun rosplan_knowledge_base knowledgeBase __name:=rosplan_knowledge_base _domain_path:=DOMAIN _problem_path:=PROBLEM _use_unknowns:=false'">
    <env name="PDDL_REFINE" value="$(arg pddl_refine)" />
  </node>
</launch>

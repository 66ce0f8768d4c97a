<mujoco model="nao_v5_replay">
  <!-- The replay scene of nao_replay: scene.xml (the simulated world, unchanged: nao_sim never
       loads this file) plus visual-only decorations that no contact can touch (contype and
       conaffinity 0; nao_replay only poses the model, it never steps physics): a sky, brighter
       light with shadows, and the lines and goals of an SPL field (9 x 6 m, 50 mm lines, 2020
       rules' penalty area 1.65 x 4 m, goal area 0.6 x 2.2 m, penalty mark 1.3 m, centre circle
       0.75 m radius, goal 1.5 m wide and 0.8 m high) with the robot at kick-off on the centre
       spot, kicking towards +x. Written by hand from those dimensions; docs/sim.md "Replay". -->
  <include file="scene.xml"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.45 0.45 0.45" specular="0.1 0.1 0.1"/>
    <quality shadowsize="4096"/>
    <map znear="0.01" zfar="60"/>
  </visual>
  <asset>
    <texture name="replay_sky" type="skybox" builtin="gradient" rgb1="0.45 0.65 0.9" rgb2="0.9 0.95 1" width="256" height="256"/>
    <material name="line" rgba="0.97 0.97 0.97 1" specular="0.1" emission="0.6"/>
  </asset>
  <worldbody>
    <light name="sun" pos="-2 -3 6" dir="0.3 0.45 -1" directional="true" castshadow="true" diffuse="0.6 0.6 0.6"/>
    <geom name="line_centre" type="box" pos="0.0000 0.0000 0.002" size="3.0250 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="line_side_l" type="box" pos="0.0000 3.0000 0.002" size="4.5250 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="line_side_r" type="box" pos="0.0000 -3.0000 0.002" size="4.5250 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="line_goal_opp" type="box" pos="4.5000 0.0000 0.002" size="3.0250 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="line_goal_own" type="box" pos="-4.5000 0.0000 0.002" size="3.0250 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="penalty_opp_front" type="box" pos="2.8500 0.0000 0.002" size="2.0250 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="penalty_opp_l" type="box" pos="3.6750 2.0000 0.002" size="0.8500 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="penalty_opp_r" type="box" pos="3.6750 -2.0000 0.002" size="0.8500 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="goalbox_opp_front" type="box" pos="3.9000 0.0000 0.002" size="1.1250 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="goalbox_opp_l" type="box" pos="4.2000 1.1000 0.002" size="0.3250 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="goalbox_opp_r" type="box" pos="4.2000 -1.1000 0.002" size="0.3250 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="mark_opp_a" type="box" pos="3.2000 0.0000 0.002" size="0.0750 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="mark_opp_b" type="box" pos="3.2000 0.0000 0.002" size="0.0750 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="penalty_own_front" type="box" pos="-2.8500 0.0000 0.002" size="2.0250 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="penalty_own_l" type="box" pos="-3.6750 2.0000 0.002" size="0.8500 0.025 0.0008" quat="0.000000 0 0 1.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="penalty_own_r" type="box" pos="-3.6750 -2.0000 0.002" size="0.8500 0.025 0.0008" quat="0.000000 0 0 1.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="goalbox_own_front" type="box" pos="-3.9000 0.0000 0.002" size="1.1250 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="goalbox_own_l" type="box" pos="-4.2000 1.1000 0.002" size="0.3250 0.025 0.0008" quat="0.000000 0 0 1.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="goalbox_own_r" type="box" pos="-4.2000 -1.1000 0.002" size="0.3250 0.025 0.0008" quat="0.000000 0 0 1.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="mark_own_a" type="box" pos="-3.2000 0.0000 0.002" size="0.0750 0.025 0.0008" quat="1.000000 0 0 0.000000" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="mark_own_b" type="box" pos="-3.2000 0.0000 0.002" size="0.0750 0.025 0.0008" quat="0.707107 0 0 0.707107" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_0" type="box" pos="0.7468 0.0489 0.002" size="0.0741 0.025 0.0008" quat="0.683592 0 0 0.729864" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_1" type="box" pos="0.7340 0.1460 0.002" size="0.0741 0.025 0.0008" quat="0.634393 0 0 0.773010" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_2" type="box" pos="0.7087 0.2406 0.002" size="0.0741 0.025 0.0008" quat="0.582478 0 0 0.812847" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_3" type="box" pos="0.6712 0.3310 0.002" size="0.0741 0.025 0.0008" quat="0.528068 0 0 0.849202" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_4" type="box" pos="0.6223 0.4158 0.002" size="0.0741 0.025 0.0008" quat="0.471397 0 0 0.881921" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_5" type="box" pos="0.5627 0.4935 0.002" size="0.0741 0.025 0.0008" quat="0.412707 0 0 0.910864" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_6" type="box" pos="0.4935 0.5627 0.002" size="0.0741 0.025 0.0008" quat="0.352250 0 0 0.935906" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_7" type="box" pos="0.4158 0.6223 0.002" size="0.0741 0.025 0.0008" quat="0.290285 0 0 0.956940" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_8" type="box" pos="0.3310 0.6712 0.002" size="0.0741 0.025 0.0008" quat="0.227076 0 0 0.973877" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_9" type="box" pos="0.2406 0.7087 0.002" size="0.0741 0.025 0.0008" quat="0.162895 0 0 0.986643" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_10" type="box" pos="0.1460 0.7340 0.002" size="0.0741 0.025 0.0008" quat="0.098017 0 0 0.995185" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_11" type="box" pos="0.0489 0.7468 0.002" size="0.0741 0.025 0.0008" quat="0.032719 0 0 0.999465" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_12" type="box" pos="-0.0489 0.7468 0.002" size="0.0741 0.025 0.0008" quat="0.032719 0 0 -0.999465" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_13" type="box" pos="-0.1460 0.7340 0.002" size="0.0741 0.025 0.0008" quat="0.098017 0 0 -0.995185" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_14" type="box" pos="-0.2406 0.7087 0.002" size="0.0741 0.025 0.0008" quat="0.162895 0 0 -0.986643" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_15" type="box" pos="-0.3310 0.6712 0.002" size="0.0741 0.025 0.0008" quat="0.227076 0 0 -0.973877" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_16" type="box" pos="-0.4158 0.6223 0.002" size="0.0741 0.025 0.0008" quat="0.290285 0 0 -0.956940" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_17" type="box" pos="-0.4935 0.5627 0.002" size="0.0741 0.025 0.0008" quat="0.352250 0 0 -0.935906" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_18" type="box" pos="-0.5627 0.4935 0.002" size="0.0741 0.025 0.0008" quat="0.412707 0 0 -0.910864" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_19" type="box" pos="-0.6223 0.4158 0.002" size="0.0741 0.025 0.0008" quat="0.471397 0 0 -0.881921" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_20" type="box" pos="-0.6712 0.3310 0.002" size="0.0741 0.025 0.0008" quat="0.528068 0 0 -0.849202" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_21" type="box" pos="-0.7087 0.2406 0.002" size="0.0741 0.025 0.0008" quat="0.582478 0 0 -0.812847" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_22" type="box" pos="-0.7340 0.1460 0.002" size="0.0741 0.025 0.0008" quat="0.634393 0 0 -0.773010" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_23" type="box" pos="-0.7468 0.0489 0.002" size="0.0741 0.025 0.0008" quat="0.683592 0 0 -0.729864" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_24" type="box" pos="-0.7468 -0.0489 0.002" size="0.0741 0.025 0.0008" quat="0.729864 0 0 -0.683592" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_25" type="box" pos="-0.7340 -0.1460 0.002" size="0.0741 0.025 0.0008" quat="0.773010 0 0 -0.634393" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_26" type="box" pos="-0.7087 -0.2406 0.002" size="0.0741 0.025 0.0008" quat="0.812847 0 0 -0.582478" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_27" type="box" pos="-0.6712 -0.3310 0.002" size="0.0741 0.025 0.0008" quat="0.849202 0 0 -0.528068" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_28" type="box" pos="-0.6223 -0.4158 0.002" size="0.0741 0.025 0.0008" quat="0.881921 0 0 -0.471397" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_29" type="box" pos="-0.5627 -0.4935 0.002" size="0.0741 0.025 0.0008" quat="0.910864 0 0 -0.412707" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_30" type="box" pos="-0.4935 -0.5627 0.002" size="0.0741 0.025 0.0008" quat="0.935906 0 0 -0.352250" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_31" type="box" pos="-0.4158 -0.6223 0.002" size="0.0741 0.025 0.0008" quat="0.956940 0 0 -0.290285" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_32" type="box" pos="-0.3310 -0.6712 0.002" size="0.0741 0.025 0.0008" quat="0.973877 0 0 -0.227076" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_33" type="box" pos="-0.2406 -0.7087 0.002" size="0.0741 0.025 0.0008" quat="0.986643 0 0 -0.162895" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_34" type="box" pos="-0.1460 -0.7340 0.002" size="0.0741 0.025 0.0008" quat="0.995185 0 0 -0.098017" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_35" type="box" pos="-0.0489 -0.7468 0.002" size="0.0741 0.025 0.0008" quat="0.999465 0 0 -0.032719" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_36" type="box" pos="0.0489 -0.7468 0.002" size="0.0741 0.025 0.0008" quat="0.999465 0 0 0.032719" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_37" type="box" pos="0.1460 -0.7340 0.002" size="0.0741 0.025 0.0008" quat="0.995185 0 0 0.098017" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_38" type="box" pos="0.2406 -0.7087 0.002" size="0.0741 0.025 0.0008" quat="0.986643 0 0 0.162895" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_39" type="box" pos="0.3310 -0.6712 0.002" size="0.0741 0.025 0.0008" quat="0.973877 0 0 0.227076" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_40" type="box" pos="0.4158 -0.6223 0.002" size="0.0741 0.025 0.0008" quat="0.956940 0 0 0.290285" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_41" type="box" pos="0.4935 -0.5627 0.002" size="0.0741 0.025 0.0008" quat="0.935906 0 0 0.352250" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_42" type="box" pos="0.5627 -0.4935 0.002" size="0.0741 0.025 0.0008" quat="0.910864 0 0 0.412707" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_43" type="box" pos="0.6223 -0.4158 0.002" size="0.0741 0.025 0.0008" quat="0.881921 0 0 0.471397" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_44" type="box" pos="0.6712 -0.3310 0.002" size="0.0741 0.025 0.0008" quat="0.849202 0 0 0.528068" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_45" type="box" pos="0.7087 -0.2406 0.002" size="0.0741 0.025 0.0008" quat="0.812847 0 0 0.582478" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_46" type="box" pos="0.7340 -0.1460 0.002" size="0.0741 0.025 0.0008" quat="0.773010 0 0 0.634393" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="circle_47" type="box" pos="0.7468 -0.0489 0.002" size="0.0741 0.025 0.0008" quat="0.729864 0 0 0.683592" material="line" contype="0" conaffinity="0" group="1"/>
    <geom name="post_opp_l" type="cylinder" pos="4.550 0.8 0.4" size="0.05 0.4" rgba="1 1 1 1" contype="0" conaffinity="0" group="1"/>
    <geom name="post_opp_r" type="cylinder" pos="4.550 -0.8 0.4" size="0.05 0.4" rgba="1 1 1 1" contype="0" conaffinity="0" group="1"/>
    <geom name="bar_opp" type="cylinder" fromto="4.550 -0.8 0.8 4.550 0.8 0.8" size="0.05" rgba="1 1 1 1" contype="0" conaffinity="0" group="1"/>
    <geom name="post_own_l" type="cylinder" pos="-4.550 0.8 0.4" size="0.05 0.4" rgba="1 1 1 1" contype="0" conaffinity="0" group="1"/>
    <geom name="post_own_r" type="cylinder" pos="-4.550 -0.8 0.4" size="0.05 0.4" rgba="1 1 1 1" contype="0" conaffinity="0" group="1"/>
    <geom name="bar_own" type="cylinder" fromto="-4.550 -0.8 0.8 -4.550 0.8 0.8" size="0.05" rgba="1 1 1 1" contype="0" conaffinity="0" group="1"/>
  </worldbody>
</mujoco>

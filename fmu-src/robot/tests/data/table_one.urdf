<?xml version="1.0"?>
<!-- The Table I arm of kinematics::presets::table_one() (modified DH) as a URDF, written by
     fmu-src/robot/tests/table_one_urdf.rs; regenerate with
     QDDOT_BLESS=1 cargo test -p robot --test table_one_urdf -->
<robot name="table_one">
  <link name="base"/>
  <link name="link1"><inertial><origin xyz="0 0.02 -0.1" rpy="0 0 0"/><mass value="4"/><inertia ixx="0.016933333333333335" ixy="0" ixz="0" iyy="0.016933333333333335" iyz="0" izz="0.0072"/></inertial></link>
  <link name="link2"><inertial><origin xyz="0 0.12 0.02" rpy="0 0 0"/><mass value="4"/><inertia ixx="0.016933333333333335" ixy="0" ixz="0" iyy="0.0072" iyz="0" izz="0.016933333333333335"/></inertial></link>
  <link name="link3"><inertial><origin xyz="0 -0.02 -0.1" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.012700000000000001" ixy="0" ixz="0" iyy="0.012700000000000001" iyz="0" izz="0.005399999999999999"/></inertial></link>
  <link name="link4"><inertial><origin xyz="0 -0.1 0.02" rpy="0 0 0"/><mass value="2.7"/><inertia ixx="0.011430000000000003" ixy="0" ixz="0" iyy="0.00486" iyz="0" izz="0.011430000000000003"/></inertial></link>
  <link name="link5"><inertial><origin xyz="0 0.02 -0.1" rpy="0 0 0"/><mass value="1.7"/><inertia ixx="0.006176666666666666" ixy="0" ixz="0" iyy="0.006176666666666666" iyz="0" izz="0.002125"/></inertial></link>
  <link name="link6"><inertial><origin xyz="0 0.03 0" rpy="0 0 0"/><mass value="1.8"/><inertia ixx="0.0026250000000000006" ixy="0" ixz="0" iyy="0.0022500000000000003" iyz="0" izz="0.0026250000000000006"/></inertial></link>
  <link name="link7"><inertial><origin xyz="0.01875 0 0.07875" rpy="0 0 0"/><mass value="0.8"/><inertia ixx="0.0006445833333333332" ixy="0" ixz="-0.00016874999999999998" iyy="0.0029466666666666664" iyz="0" izz="0.0030754166666666664"/></inertial></link>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.31" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="176" velocity="1.9198621771937625"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="176" velocity="1.9198621771937625"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0.4 2.4492935982947065e-17" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="2.234021442552742"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100" velocity="2.234021442552742"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 -0.39 2.3880612583373387e-17" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="3.5604716740684323"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="38" velocity="3.2114058236695664"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/><child link="link7"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="38" velocity="3.2114058236695664"/>
  </joint>
</robot>

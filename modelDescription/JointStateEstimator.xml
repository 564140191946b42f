<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="JointStateEstimator" guid="{859bf7a5-5ef4-93a4-0e05-90a65d8ce85e}" description="Joint position, velocity and acceleration estimation for a 7-joint arm: the decentralised EKF chain of Birjandi, Kühn, Haddadin (IROS 2019) fusing encoders with one accelerometer per link, its constant-jerk KF, and encoder-only baselines" version="0.1.0" generationTool="qddot fmi2 export layer" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="JointStateEstimator" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit s="-3" rad="1"/>
    </Unit>
    <Unit name="rad2/s7">
      <BaseUnit s="-7" rad="2"/>
    </Unit>
    <Unit name="m2/s5">
      <BaseUnit m="2" s="-5"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="EstimatorKind" description="The estimator that runs">
      <Enumeration>
        <Item name="ekf" value="1" description="EKF chain on encoder + link accelerometers (the paper's method)"/>
        <Item name="kf" value="2" description="constant-jerk Kalman filter on the encoder alone"/>
        <Item name="fd" value="3" description="backward differences of the encoder"/>
        <Item name="fd_butterworth" value="4" description="backward differences + 2nd-order Butterworth low-pass"/>
        <Item name="ca_kf" value="5" description="constant-acceleration Kalman filter on the encoder alone"/>
        <Item name="savitzky_golay" value="6" description="causal Savitzky-Golay differentiator"/>
        <Item name="levant" value="7" description="Levant's robust exact differentiator, order 2"/>
        <Item name="ekf_full" value="8" description="one EKF over all joints, every encoder and accelerometer axis, exact chain Jacobian"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="EstimatorMode" description="What the estimator does">
      <Enumeration>
        <Item name="estimate" value="1" description="run the estimator"/>
        <Item name="calibrate" value="2" description="also calibrate each accelerometer's mounting and bias while its joint is excited"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CalibrationMethod" description="How calibrate mode models each link's motion">
      <Enumeration>
        <Item name="tracked" value="1" description="every link's motion from all joints' references by forward kinematics"/>
        <Item name="single_joint" value="2" description="the paper's: only the excited joint's motion, in its own window"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="EstimatorRobot" description="The kinematic chain (EKF)">
      <Enumeration>
        <Item name="table_one" value="1" description="the paper's Table I arm (KUKA LWR4+-like)"/>
        <Item name="panda" value="2" description="Franka Emika Panda"/>
        <Item name="custom" value="3" description="the robot this FMU was packed for (resources/robot.json)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: re-initialisations, mode changes"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logCalls" description="Every fmi2 function call (verbose)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="20.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="estimator" valueReference="0" description="Estimator: ekf (encoder + accelerometers, the paper's method) | kf (constant-jerk KF, encoder only) | fd (backward differences) | fd_butterworth | ca_kf | savitzky_golay | levant | ekf_full (one EKF over all joints, every sensor)" causality="parameter" variability="fixed">
      <Enumeration declaredType="EstimatorKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="1" description="estimate: run the estimator | calibrate: also calibrate each accelerometer's mounting and bias while its joint is excited (inputs q_ref[i], qd_ref[i], qdd_ref[i], calibration_joint; outputs cal[i].*)" causality="parameter" variability="fixed">
      <Enumeration declaredType="EstimatorMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.output_file" valueReference="2" description="Calibrate mode: path of the calibration file (JSON, format qddot-calibration/1) written each time a sensor is solved and at fmi2Terminate; empty: none" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="calibration.sensor_cutoff" valueReference="3" description="Calibrate mode: cut-off of the accelerometer's own 2nd-order low-pass, applied to the modelled readings (0: off)" causality="parameter" variability="fixed">
      <Real unit="Hz" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.method" valueReference="4" description="Calibrate mode: tracked (every link's motion from all joints' references by forward kinematics; default) | single_joint (the paper's: only the excited joint's motion, in its own window)" causality="parameter" variability="fixed">
      <Enumeration declaredType="CalibrationMethod" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="robot" valueReference="5" description="Kinematic chain (EKF): table_one | panda | custom (the robot this FMU was packed for, resources/robot.json); any other chain goes in config_json" causality="parameter" variability="fixed">
      <Enumeration declaredType="EstimatorRobot" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="config_json" valueReference="6" description="Complete estimator configuration as JSON (schema: estimator::EstimatorConfig); replaces every other parameter when not empty" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="calibration_file" valueReference="7" description="Path of a calibration file (JSON written by calibration) whose sensor poses and biases replace acc_pose[i].* and acc_bias[i].*; empty: use the parameters" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].d" valueReference="8" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].d" valueReference="9" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27244265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].d" valueReference="10" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27244265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].d" valueReference="11" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27244265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].d" valueReference="12" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.26575364531836626"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].d" valueReference="13" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].d" valueReference="14" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.08"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].theta" valueReference="15" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].theta" valueReference="16" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].theta" valueReference="17" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].theta" valueReference="18" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].theta" valueReference="19" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].theta" valueReference="20" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].theta" valueReference="21" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].r" valueReference="22" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.105"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].r" valueReference="23" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].r" valueReference="24" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].r" valueReference="25" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].r" valueReference="26" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].r" valueReference="27" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].r" valueReference="28" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].alpha" valueReference="29" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].alpha" valueReference="30" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.3951358332893844"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].alpha" valueReference="31" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.3172531470953057"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].alpha" valueReference="32" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.746456820300409"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].alpha" valueReference="33" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.289626326416521"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].alpha" valueReference="34" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].alpha" valueReference="35" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[1].x" valueReference="36" description="Nominal bias of the x axis of the accelerometer on link 1 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[2].x" valueReference="37" description="Nominal bias of the x axis of the accelerometer on link 2 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[3].x" valueReference="38" description="Nominal bias of the x axis of the accelerometer on link 3 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[4].x" valueReference="39" description="Nominal bias of the x axis of the accelerometer on link 4 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[5].x" valueReference="40" description="Nominal bias of the x axis of the accelerometer on link 5 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[6].x" valueReference="41" description="Nominal bias of the x axis of the accelerometer on link 6 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[7].x" valueReference="42" description="Nominal bias of the x axis of the accelerometer on link 7 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[1].y" valueReference="43" description="Nominal bias of the y axis of the accelerometer on link 1 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[2].y" valueReference="44" description="Nominal bias of the y axis of the accelerometer on link 2 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[3].y" valueReference="45" description="Nominal bias of the y axis of the accelerometer on link 3 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[4].y" valueReference="46" description="Nominal bias of the y axis of the accelerometer on link 4 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[5].y" valueReference="47" description="Nominal bias of the y axis of the accelerometer on link 5 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[6].y" valueReference="48" description="Nominal bias of the y axis of the accelerometer on link 6 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[7].y" valueReference="49" description="Nominal bias of the y axis of the accelerometer on link 7 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[1].z" valueReference="50" description="Nominal bias of the z axis of the accelerometer on link 1 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[2].z" valueReference="51" description="Nominal bias of the z axis of the accelerometer on link 2 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[3].z" valueReference="52" description="Nominal bias of the z axis of the accelerometer on link 3 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[4].z" valueReference="53" description="Nominal bias of the z axis of the accelerometer on link 4 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[5].z" valueReference="54" description="Nominal bias of the z axis of the accelerometer on link 5 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[6].z" valueReference="55" description="Nominal bias of the z axis of the accelerometer on link 6 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[7].z" valueReference="56" description="Nominal bias of the z axis of the accelerometer on link 7 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_q" valueReference="57" description="Encoder noise standard deviation (R of the q row)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0002876213977285577"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_a" valueReference="58" description="Accelerometer noise standard deviation per axis (R of the accelerometer rows)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.066"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_lag" valueReference="59" description="Time constant of the encoder low-pass modelled in the measurement row (0: off)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0005305164769729845"/>
    </ScalarVariable>
    <ScalarVariable name="snap_density" valueReference="60" description="White-snap density S of the EKF's constant-jerk model (Q)" causality="parameter" variability="fixed">
      <Real unit="rad2/s7" start="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="kf_snap_density" valueReference="61" description="White-snap density S of the constant-jerk KF" causality="parameter" variability="fixed">
      <Real unit="rad2/s7" start="600000.0"/>
    </ScalarVariable>
    <ScalarVariable name="bias_random_walk_density" valueReference="62" description="Random-walk density of the accelerometer bias states" causality="parameter" variability="fixed">
      <Real unit="m2/s5" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="bias_states" valueReference="63" description="Estimate accelerometer biases online as random walks (tracks the temperature drift)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.q" valueReference="64" description="Initial standard deviation of q" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.qd" valueReference="65" description="Initial standard deviation of q̇" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.qdd" valueReference="66" description="Initial standard deviation of q̈" causality="parameter" variability="fixed">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.qddd" valueReference="67" description="Initial standard deviation of the jerk" causality="parameter" variability="fixed">
      <Real unit="rad/s3" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.bias" valueReference="68" description="Initial standard deviation of the bias states" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="butterworth.velocity_cutoff" valueReference="69" description="fd_butterworth: cut-off of the velocity filter" causality="parameter" variability="fixed">
      <Real unit="Hz" start="40.0"/>
    </ScalarVariable>
    <ScalarVariable name="butterworth.acceleration_cutoff" valueReference="70" description="fd_butterworth: cut-off of the acceleration filter" causality="parameter" variability="fixed">
      <Real unit="Hz" start="25.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[1]" valueReference="71" description="Measured link position of joint 1 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[2]" valueReference="72" description="Measured link position of joint 2 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[3]" valueReference="73" description="Measured link position of joint 3 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[4]" valueReference="74" description="Measured link position of joint 4 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="-1.3"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[5]" valueReference="75" description="Measured link position of joint 5 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[6]" valueReference="76" description="Measured link position of joint 6 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[7]" valueReference="77" description="Measured link position of joint 7 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].x" valueReference="78" description="Accelerometer on link 1, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].x" valueReference="79" description="Accelerometer on link 2, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].x" valueReference="80" description="Accelerometer on link 3, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].x" valueReference="81" description="Accelerometer on link 4, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].x" valueReference="82" description="Accelerometer on link 5, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].x" valueReference="83" description="Accelerometer on link 6, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].x" valueReference="84" description="Accelerometer on link 7, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].y" valueReference="85" description="Accelerometer on link 1, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].y" valueReference="86" description="Accelerometer on link 2, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].y" valueReference="87" description="Accelerometer on link 3, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].y" valueReference="88" description="Accelerometer on link 4, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].y" valueReference="89" description="Accelerometer on link 5, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].y" valueReference="90" description="Accelerometer on link 6, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].y" valueReference="91" description="Accelerometer on link 7, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].z" valueReference="92" description="Accelerometer on link 1, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].z" valueReference="93" description="Accelerometer on link 2, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].z" valueReference="94" description="Accelerometer on link 3, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].z" valueReference="95" description="Accelerometer on link 4, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].z" valueReference="96" description="Accelerometer on link 5, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].z" valueReference="97" description="Accelerometer on link 6, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].z" valueReference="98" description="Accelerometer on link 7, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[1]" valueReference="99" description="Calibrate mode: link position of joint 1 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[2]" valueReference="100" description="Calibrate mode: link position of joint 2 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[3]" valueReference="101" description="Calibrate mode: link position of joint 3 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[4]" valueReference="102" description="Calibrate mode: link position of joint 4 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[5]" valueReference="103" description="Calibrate mode: link position of joint 5 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[6]" valueReference="104" description="Calibrate mode: link position of joint 6 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref[7]" valueReference="105" description="Calibrate mode: link position of joint 7 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[1]" valueReference="106" description="Calibrate mode: link velocity of joint 1 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[2]" valueReference="107" description="Calibrate mode: link velocity of joint 2 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[3]" valueReference="108" description="Calibrate mode: link velocity of joint 3 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[4]" valueReference="109" description="Calibrate mode: link velocity of joint 4 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[5]" valueReference="110" description="Calibrate mode: link velocity of joint 5 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[6]" valueReference="111" description="Calibrate mode: link velocity of joint 6 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_ref[7]" valueReference="112" description="Calibrate mode: link velocity of joint 7 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[1]" valueReference="113" description="Calibrate mode: link acceleration of joint 1 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[2]" valueReference="114" description="Calibrate mode: link acceleration of joint 2 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[3]" valueReference="115" description="Calibrate mode: link acceleration of joint 3 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[4]" valueReference="116" description="Calibrate mode: link acceleration of joint 4 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[5]" valueReference="117" description="Calibrate mode: link acceleration of joint 5 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[6]" valueReference="118" description="Calibrate mode: link acceleration of joint 6 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_ref[7]" valueReference="119" description="Calibrate mode: link acceleration of joint 7 (accurately known: external tracking, or the plant's truth)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration_joint" valueReference="120" description="Calibrate mode: the joint being excited alone (1..7; 0: none). Connect JointTrajectory's excited_joint" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[1]" valueReference="121" description="Estimated link position, joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[2]" valueReference="122" description="Estimated link position, joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[3]" valueReference="123" description="Estimated link position, joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[4]" valueReference="124" description="Estimated link position, joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[5]" valueReference="125" description="Estimated link position, joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[6]" valueReference="126" description="Estimated link position, joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[7]" valueReference="127" description="Estimated link position, joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[1]" valueReference="128" description="Estimated link velocity, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[2]" valueReference="129" description="Estimated link velocity, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[3]" valueReference="130" description="Estimated link velocity, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[4]" valueReference="131" description="Estimated link velocity, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[5]" valueReference="132" description="Estimated link velocity, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[6]" valueReference="133" description="Estimated link velocity, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[7]" valueReference="134" description="Estimated link velocity, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[1]" valueReference="135" description="Estimated link acceleration, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[2]" valueReference="136" description="Estimated link acceleration, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[3]" valueReference="137" description="Estimated link acceleration, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[4]" valueReference="138" description="Estimated link acceleration, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[5]" valueReference="139" description="Estimated link acceleration, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[6]" valueReference="140" description="Estimated link acceleration, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[7]" valueReference="141" description="Estimated link acceleration, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[1]" valueReference="142" description="Standard deviation of the position estimate, joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[2]" valueReference="143" description="Standard deviation of the position estimate, joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[3]" valueReference="144" description="Standard deviation of the position estimate, joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[4]" valueReference="145" description="Standard deviation of the position estimate, joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[5]" valueReference="146" description="Standard deviation of the position estimate, joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[6]" valueReference="147" description="Standard deviation of the position estimate, joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[7]" valueReference="148" description="Standard deviation of the position estimate, joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[1]" valueReference="149" description="Standard deviation of the velocity estimate, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[2]" valueReference="150" description="Standard deviation of the velocity estimate, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[3]" valueReference="151" description="Standard deviation of the velocity estimate, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[4]" valueReference="152" description="Standard deviation of the velocity estimate, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[5]" valueReference="153" description="Standard deviation of the velocity estimate, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[6]" valueReference="154" description="Standard deviation of the velocity estimate, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[7]" valueReference="155" description="Standard deviation of the velocity estimate, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[1]" valueReference="156" description="Standard deviation of the acceleration estimate, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[2]" valueReference="157" description="Standard deviation of the acceleration estimate, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[3]" valueReference="158" description="Standard deviation of the acceleration estimate, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[4]" valueReference="159" description="Standard deviation of the acceleration estimate, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[5]" valueReference="160" description="Standard deviation of the acceleration estimate, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[6]" valueReference="161" description="Standard deviation of the acceleration estimate, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[7]" valueReference="162" description="Standard deviation of the acceleration estimate, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[1].x" valueReference="163" description="Estimated bias of the x axis of the accelerometer on link 1" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[2].x" valueReference="164" description="Estimated bias of the x axis of the accelerometer on link 2" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[3].x" valueReference="165" description="Estimated bias of the x axis of the accelerometer on link 3" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[4].x" valueReference="166" description="Estimated bias of the x axis of the accelerometer on link 4" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[5].x" valueReference="167" description="Estimated bias of the x axis of the accelerometer on link 5" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[6].x" valueReference="168" description="Estimated bias of the x axis of the accelerometer on link 6" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[7].x" valueReference="169" description="Estimated bias of the x axis of the accelerometer on link 7" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[1].y" valueReference="170" description="Estimated bias of the y axis of the accelerometer on link 1" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[2].y" valueReference="171" description="Estimated bias of the y axis of the accelerometer on link 2" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[3].y" valueReference="172" description="Estimated bias of the y axis of the accelerometer on link 3" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[4].y" valueReference="173" description="Estimated bias of the y axis of the accelerometer on link 4" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[5].y" valueReference="174" description="Estimated bias of the y axis of the accelerometer on link 5" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[6].y" valueReference="175" description="Estimated bias of the y axis of the accelerometer on link 6" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[7].y" valueReference="176" description="Estimated bias of the y axis of the accelerometer on link 7" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[1].z" valueReference="177" description="Estimated bias of the z axis of the accelerometer on link 1" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[2].z" valueReference="178" description="Estimated bias of the z axis of the accelerometer on link 2" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[3].z" valueReference="179" description="Estimated bias of the z axis of the accelerometer on link 3" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[4].z" valueReference="180" description="Estimated bias of the z axis of the accelerometer on link 4" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[5].z" valueReference="181" description="Estimated bias of the z axis of the accelerometer on link 5" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[6].z" valueReference="182" description="Estimated bias of the z axis of the accelerometer on link 6" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[7].z" valueReference="183" description="Estimated bias of the z axis of the accelerometer on link 7" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="skipped_updates" valueReference="184" description="Sensor updates skipped so far because of non-finite readings (all joints)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="resets" valueReference="185" description="Joint filters re-initialised so far (divergence or numeric failure)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].d" valueReference="186" description="Calibrate mode: estimated mounting d_S of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].d" valueReference="187" description="Calibrate mode: estimated mounting d_S of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].d" valueReference="188" description="Calibrate mode: estimated mounting d_S of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].d" valueReference="189" description="Calibrate mode: estimated mounting d_S of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].d" valueReference="190" description="Calibrate mode: estimated mounting d_S of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].d" valueReference="191" description="Calibrate mode: estimated mounting d_S of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].d" valueReference="192" description="Calibrate mode: estimated mounting d_S of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].theta" valueReference="193" description="Calibrate mode: estimated mounting θ_S of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].theta" valueReference="194" description="Calibrate mode: estimated mounting θ_S of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].theta" valueReference="195" description="Calibrate mode: estimated mounting θ_S of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].theta" valueReference="196" description="Calibrate mode: estimated mounting θ_S of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].theta" valueReference="197" description="Calibrate mode: estimated mounting θ_S of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].theta" valueReference="198" description="Calibrate mode: estimated mounting θ_S of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].theta" valueReference="199" description="Calibrate mode: estimated mounting θ_S of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].r" valueReference="200" description="Calibrate mode: estimated mounting r_S of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].r" valueReference="201" description="Calibrate mode: estimated mounting r_S of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].r" valueReference="202" description="Calibrate mode: estimated mounting r_S of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].r" valueReference="203" description="Calibrate mode: estimated mounting r_S of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].r" valueReference="204" description="Calibrate mode: estimated mounting r_S of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].r" valueReference="205" description="Calibrate mode: estimated mounting r_S of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].r" valueReference="206" description="Calibrate mode: estimated mounting r_S of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].alpha" valueReference="207" description="Calibrate mode: estimated mounting α_S of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].alpha" valueReference="208" description="Calibrate mode: estimated mounting α_S of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].alpha" valueReference="209" description="Calibrate mode: estimated mounting α_S of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].alpha" valueReference="210" description="Calibrate mode: estimated mounting α_S of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].alpha" valueReference="211" description="Calibrate mode: estimated mounting α_S of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].alpha" valueReference="212" description="Calibrate mode: estimated mounting α_S of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].alpha" valueReference="213" description="Calibrate mode: estimated mounting α_S of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].bias_x" valueReference="214" description="Calibrate mode: estimated bias (x axis) of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].bias_x" valueReference="215" description="Calibrate mode: estimated bias (x axis) of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].bias_x" valueReference="216" description="Calibrate mode: estimated bias (x axis) of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].bias_x" valueReference="217" description="Calibrate mode: estimated bias (x axis) of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].bias_x" valueReference="218" description="Calibrate mode: estimated bias (x axis) of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].bias_x" valueReference="219" description="Calibrate mode: estimated bias (x axis) of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].bias_x" valueReference="220" description="Calibrate mode: estimated bias (x axis) of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].bias_y" valueReference="221" description="Calibrate mode: estimated bias (y axis) of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].bias_y" valueReference="222" description="Calibrate mode: estimated bias (y axis) of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].bias_y" valueReference="223" description="Calibrate mode: estimated bias (y axis) of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].bias_y" valueReference="224" description="Calibrate mode: estimated bias (y axis) of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].bias_y" valueReference="225" description="Calibrate mode: estimated bias (y axis) of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].bias_y" valueReference="226" description="Calibrate mode: estimated bias (y axis) of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].bias_y" valueReference="227" description="Calibrate mode: estimated bias (y axis) of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].bias_z" valueReference="228" description="Calibrate mode: estimated bias (z axis) of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].bias_z" valueReference="229" description="Calibrate mode: estimated bias (z axis) of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].bias_z" valueReference="230" description="Calibrate mode: estimated bias (z axis) of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].bias_z" valueReference="231" description="Calibrate mode: estimated bias (z axis) of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].bias_z" valueReference="232" description="Calibrate mode: estimated bias (z axis) of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].bias_z" valueReference="233" description="Calibrate mode: estimated bias (z axis) of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].bias_z" valueReference="234" description="Calibrate mode: estimated bias (z axis) of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].std_d" valueReference="235" description="Calibrate mode: standard deviation d of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].std_d" valueReference="236" description="Calibrate mode: standard deviation d of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].std_d" valueReference="237" description="Calibrate mode: standard deviation d of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].std_d" valueReference="238" description="Calibrate mode: standard deviation d of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].std_d" valueReference="239" description="Calibrate mode: standard deviation d of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].std_d" valueReference="240" description="Calibrate mode: standard deviation d of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].std_d" valueReference="241" description="Calibrate mode: standard deviation d of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].std_theta" valueReference="242" description="Calibrate mode: standard deviation theta of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].std_theta" valueReference="243" description="Calibrate mode: standard deviation theta of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].std_theta" valueReference="244" description="Calibrate mode: standard deviation theta of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].std_theta" valueReference="245" description="Calibrate mode: standard deviation theta of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].std_theta" valueReference="246" description="Calibrate mode: standard deviation theta of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].std_theta" valueReference="247" description="Calibrate mode: standard deviation theta of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].std_theta" valueReference="248" description="Calibrate mode: standard deviation theta of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].std_r" valueReference="249" description="Calibrate mode: standard deviation r of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].std_r" valueReference="250" description="Calibrate mode: standard deviation r of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].std_r" valueReference="251" description="Calibrate mode: standard deviation r of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].std_r" valueReference="252" description="Calibrate mode: standard deviation r of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].std_r" valueReference="253" description="Calibrate mode: standard deviation r of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].std_r" valueReference="254" description="Calibrate mode: standard deviation r of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].std_r" valueReference="255" description="Calibrate mode: standard deviation r of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].std_alpha" valueReference="256" description="Calibrate mode: standard deviation alpha of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].std_alpha" valueReference="257" description="Calibrate mode: standard deviation alpha of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].std_alpha" valueReference="258" description="Calibrate mode: standard deviation alpha of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].std_alpha" valueReference="259" description="Calibrate mode: standard deviation alpha of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].std_alpha" valueReference="260" description="Calibrate mode: standard deviation alpha of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].std_alpha" valueReference="261" description="Calibrate mode: standard deviation alpha of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].std_alpha" valueReference="262" description="Calibrate mode: standard deviation alpha of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].std_bias_x" valueReference="263" description="Calibrate mode: standard deviation bias_x of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].std_bias_x" valueReference="264" description="Calibrate mode: standard deviation bias_x of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].std_bias_x" valueReference="265" description="Calibrate mode: standard deviation bias_x of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].std_bias_x" valueReference="266" description="Calibrate mode: standard deviation bias_x of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].std_bias_x" valueReference="267" description="Calibrate mode: standard deviation bias_x of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].std_bias_x" valueReference="268" description="Calibrate mode: standard deviation bias_x of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].std_bias_x" valueReference="269" description="Calibrate mode: standard deviation bias_x of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].std_bias_y" valueReference="270" description="Calibrate mode: standard deviation bias_y of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].std_bias_y" valueReference="271" description="Calibrate mode: standard deviation bias_y of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].std_bias_y" valueReference="272" description="Calibrate mode: standard deviation bias_y of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].std_bias_y" valueReference="273" description="Calibrate mode: standard deviation bias_y of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].std_bias_y" valueReference="274" description="Calibrate mode: standard deviation bias_y of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].std_bias_y" valueReference="275" description="Calibrate mode: standard deviation bias_y of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].std_bias_y" valueReference="276" description="Calibrate mode: standard deviation bias_y of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].std_bias_z" valueReference="277" description="Calibrate mode: standard deviation bias_z of the accelerometer on link 1 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].std_bias_z" valueReference="278" description="Calibrate mode: standard deviation bias_z of the accelerometer on link 2 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].std_bias_z" valueReference="279" description="Calibrate mode: standard deviation bias_z of the accelerometer on link 3 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].std_bias_z" valueReference="280" description="Calibrate mode: standard deviation bias_z of the accelerometer on link 4 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].std_bias_z" valueReference="281" description="Calibrate mode: standard deviation bias_z of the accelerometer on link 5 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].std_bias_z" valueReference="282" description="Calibrate mode: standard deviation bias_z of the accelerometer on link 6 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].std_bias_z" valueReference="283" description="Calibrate mode: standard deviation bias_z of the accelerometer on link 7 (nominal until solved)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].observable" valueReference="284" description="Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor 1 is determined by the excitation (the others stay at the nominal value)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].observable" valueReference="285" description="Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor 2 is determined by the excitation (the others stay at the nominal value)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].observable" valueReference="286" description="Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor 3 is determined by the excitation (the others stay at the nominal value)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].observable" valueReference="287" description="Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor 4 is determined by the excitation (the others stay at the nominal value)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].observable" valueReference="288" description="Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor 5 is determined by the excitation (the others stay at the nominal value)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].observable" valueReference="289" description="Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor 6 is determined by the excitation (the others stay at the nominal value)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].observable" valueReference="290" description="Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor 7 is determined by the excitation (the others stay at the nominal value)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cal[1].converged" valueReference="291" description="Calibrate mode: sensor 1 has been solved (its window closed and the solution converged)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="cal[2].converged" valueReference="292" description="Calibrate mode: sensor 2 has been solved (its window closed and the solution converged)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="cal[3].converged" valueReference="293" description="Calibrate mode: sensor 3 has been solved (its window closed and the solution converged)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="cal[4].converged" valueReference="294" description="Calibrate mode: sensor 4 has been solved (its window closed and the solution converged)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="cal[5].converged" valueReference="295" description="Calibrate mode: sensor 5 has been solved (its window closed and the solution converged)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="cal[6].converged" valueReference="296" description="Calibrate mode: sensor 6 has been solved (its window closed and the solution converged)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="cal[7].converged" valueReference="297" description="Calibrate mode: sensor 7 has been solved (its window closed and the solution converged)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="use_gyro" valueReference="298" description="ekf, ekf_full: fuse the link gyros (inputs gyro[i].*, sensor frame of the accelerometer); ekf: each joint's update gains the gyro row along its axis, with a gyro-bias state; ekf_full: every gyro axis through the whole chain, 3 gyro-bias states per link" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_g" valueReference="299" description="Gyro noise standard deviation per axis (R of the gyro rows)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.0055"/>
    </ScalarVariable>
    <ScalarVariable name="fault_detection" valueReference="300" description="ekf, ekf_full: watch each accelerometer (and gyro) through its normalised innovations (windowed chi-square and stuck tests, with hysteresis); a sensor found faulty is not used (its joint falls back on its encoder-driven model) until it behaves again for fault_detection.recovery_time" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault_detection.false_alarm_rate" valueReference="301" description="Nominal false-alarm probability of one window test of the fault detection (sets the chi-square threshold)" causality="parameter" variability="fixed">
      <Real start="1e-9"/>
    </ScalarVariable>
    <ScalarVariable name="fault_detection.recovery_time" valueReference="302" description="Time a faulty sensor must pass every test before it is used again" causality="parameter" variability="fixed">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[1].x" valueReference="303" description="Gyro on link 1, x axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[2].x" valueReference="304" description="Gyro on link 2, x axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[3].x" valueReference="305" description="Gyro on link 3, x axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[4].x" valueReference="306" description="Gyro on link 4, x axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[5].x" valueReference="307" description="Gyro on link 5, x axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[6].x" valueReference="308" description="Gyro on link 6, x axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[7].x" valueReference="309" description="Gyro on link 7, x axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[1].y" valueReference="310" description="Gyro on link 1, y axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[2].y" valueReference="311" description="Gyro on link 2, y axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[3].y" valueReference="312" description="Gyro on link 3, y axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[4].y" valueReference="313" description="Gyro on link 4, y axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[5].y" valueReference="314" description="Gyro on link 5, y axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[6].y" valueReference="315" description="Gyro on link 6, y axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[7].y" valueReference="316" description="Gyro on link 7, y axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[1].z" valueReference="317" description="Gyro on link 1, z axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[2].z" valueReference="318" description="Gyro on link 2, z axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[3].z" valueReference="319" description="Gyro on link 3, z axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[4].z" valueReference="320" description="Gyro on link 4, z axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[5].z" valueReference="321" description="Gyro on link 5, z axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[6].z" valueReference="322" description="Gyro on link 6, z axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[7].z" valueReference="323" description="Gyro on link 7, z axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_ok[1]" valueReference="324" description="The accelerometer of link 1 is in use (false: isolated by the fault detection)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor_ok[2]" valueReference="325" description="The accelerometer of link 2 is in use (false: isolated by the fault detection)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor_ok[3]" valueReference="326" description="The accelerometer of link 3 is in use (false: isolated by the fault detection)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor_ok[4]" valueReference="327" description="The accelerometer of link 4 is in use (false: isolated by the fault detection)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor_ok[5]" valueReference="328" description="The accelerometer of link 5 is in use (false: isolated by the fault detection)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor_ok[6]" valueReference="329" description="The accelerometer of link 6 is in use (false: isolated by the fault detection)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor_ok[7]" valueReference="330" description="The accelerometer of link 7 is in use (false: isolated by the fault detection)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="gyro_ok[1]" valueReference="331" description="The gyro of link 1 is in use (false: isolated by the fault detection; true without gyros)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="gyro_ok[2]" valueReference="332" description="The gyro of link 2 is in use (false: isolated by the fault detection; true without gyros)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="gyro_ok[3]" valueReference="333" description="The gyro of link 3 is in use (false: isolated by the fault detection; true without gyros)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="gyro_ok[4]" valueReference="334" description="The gyro of link 4 is in use (false: isolated by the fault detection; true without gyros)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="gyro_ok[5]" valueReference="335" description="The gyro of link 5 is in use (false: isolated by the fault detection; true without gyros)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="gyro_ok[6]" valueReference="336" description="The gyro of link 6 is in use (false: isolated by the fault detection; true without gyros)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="gyro_ok[7]" valueReference="337" description="The gyro of link 7 is in use (false: isolated by the fault detection; true without gyros)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="isolated_sensors" valueReference="338" description="Sensors (accelerometers and gyros) isolated by the fault detection now" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="smoother_lag" valueReference="339" description="Fixed-lag smoothing (kf, ekf, ekf_full; 0 = off, up to 0.1): the *_smooth outputs are the estimate of the state at t - smoother_lag, smoothed by RTS over the last smoother_lag (delayed by it); with 0 they equal the filtered outputs" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth[1]" valueReference="340" description="Smoothed link position, joint 1, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth[2]" valueReference="341" description="Smoothed link position, joint 2, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth[3]" valueReference="342" description="Smoothed link position, joint 3, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth[4]" valueReference="343" description="Smoothed link position, joint 4, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth[5]" valueReference="344" description="Smoothed link position, joint 5, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth[6]" valueReference="345" description="Smoothed link position, joint 6, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth[7]" valueReference="346" description="Smoothed link position, joint 7, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth[1]" valueReference="347" description="Smoothed link velocity, joint 1, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth[2]" valueReference="348" description="Smoothed link velocity, joint 2, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth[3]" valueReference="349" description="Smoothed link velocity, joint 3, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth[4]" valueReference="350" description="Smoothed link velocity, joint 4, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth[5]" valueReference="351" description="Smoothed link velocity, joint 5, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth[6]" valueReference="352" description="Smoothed link velocity, joint 6, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth[7]" valueReference="353" description="Smoothed link velocity, joint 7, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth[1]" valueReference="354" description="Smoothed link acceleration, joint 1, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth[2]" valueReference="355" description="Smoothed link acceleration, joint 2, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth[3]" valueReference="356" description="Smoothed link acceleration, joint 3, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth[4]" valueReference="357" description="Smoothed link acceleration, joint 4, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth[5]" valueReference="358" description="Smoothed link acceleration, joint 5, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth[6]" valueReference="359" description="Smoothed link acceleration, joint 6, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth[7]" valueReference="360" description="Smoothed link acceleration, joint 7, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth_std[1]" valueReference="361" description="Standard deviation of the smoothed position, joint 1, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth_std[2]" valueReference="362" description="Standard deviation of the smoothed position, joint 2, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth_std[3]" valueReference="363" description="Standard deviation of the smoothed position, joint 3, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth_std[4]" valueReference="364" description="Standard deviation of the smoothed position, joint 4, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth_std[5]" valueReference="365" description="Standard deviation of the smoothed position, joint 5, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth_std[6]" valueReference="366" description="Standard deviation of the smoothed position, joint 6, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_smooth_std[7]" valueReference="367" description="Standard deviation of the smoothed position, joint 7, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth_std[1]" valueReference="368" description="Standard deviation of the smoothed velocity, joint 1, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth_std[2]" valueReference="369" description="Standard deviation of the smoothed velocity, joint 2, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth_std[3]" valueReference="370" description="Standard deviation of the smoothed velocity, joint 3, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth_std[4]" valueReference="371" description="Standard deviation of the smoothed velocity, joint 4, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth_std[5]" valueReference="372" description="Standard deviation of the smoothed velocity, joint 5, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth_std[6]" valueReference="373" description="Standard deviation of the smoothed velocity, joint 6, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_smooth_std[7]" valueReference="374" description="Standard deviation of the smoothed velocity, joint 7, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth_std[1]" valueReference="375" description="Standard deviation of the smoothed acceleration, joint 1, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth_std[2]" valueReference="376" description="Standard deviation of the smoothed acceleration, joint 2, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth_std[3]" valueReference="377" description="Standard deviation of the smoothed acceleration, joint 3, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth_std[4]" valueReference="378" description="Standard deviation of the smoothed acceleration, joint 4, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth_std[5]" valueReference="379" description="Standard deviation of the smoothed acceleration, joint 5, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth_std[6]" valueReference="380" description="Standard deviation of the smoothed acceleration, joint 6, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_smooth_std[7]" valueReference="381" description="Standard deviation of the smoothed acceleration, joint 7, at t - smoother_lag (delayed)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_mounted[1]" valueReference="382" description="Link 1 carries a sensor (ekf, ekf_full). false: inputs acc[1].* and gyro[1].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint 1 on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint 1)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_mounted[2]" valueReference="383" description="Link 2 carries a sensor (ekf, ekf_full). false: inputs acc[2].* and gyro[2].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint 2 on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint 2)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_mounted[3]" valueReference="384" description="Link 3 carries a sensor (ekf, ekf_full). false: inputs acc[3].* and gyro[3].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint 3 on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint 3)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_mounted[4]" valueReference="385" description="Link 4 carries a sensor (ekf, ekf_full). false: inputs acc[4].* and gyro[4].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint 4 on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint 4)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_mounted[5]" valueReference="386" description="Link 5 carries a sensor (ekf, ekf_full). false: inputs acc[5].* and gyro[5].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint 5 on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint 5)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_mounted[6]" valueReference="387" description="Link 6 carries a sensor (ekf, ekf_full). false: inputs acc[6].* and gyro[6].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint 6 on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint 6)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_mounted[7]" valueReference="388" description="Link 7 carries a sensor (ekf, ekf_full). false: inputs acc[7].* and gyro[7].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint 7 on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint 7)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="adaptive_std" valueReference="389" description="Self-calibrating standard deviations (kf, ekf, ekf_full; needs smoother_lag &gt; 0, 0.05 s recommended): per joint, every *_std and *_smooth_std output of q, qd, qdd is scaled by sqrt(mean (x_f - x_s)^2 / mean (P_f - P_s)) of the smoother's corrections over the last adaptive_std_window; the estimates are unchanged; the scale is 1 until the run is one window old" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="adaptive_std_window" valueReference="390" description="Time constant of adaptive_std's exponentially weighted averages (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="122" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="123" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="124" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="125" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="126" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="127" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="128" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="129" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="130" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="131" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="132" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="133" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="134" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="135" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="136" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="137" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="138" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="139" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="140" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="141" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="142" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="143" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="144" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="145" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="146" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="147" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="148" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="149" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="150" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="151" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="152" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="153" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="154" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="155" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="156" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="157" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="158" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="159" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="160" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="161" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="162" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="163" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="164" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="165" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="166" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="167" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="168" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="169" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="170" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="171" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="172" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="173" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="174" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="175" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="176" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="177" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="178" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="179" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="180" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="181" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="182" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="183" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="184" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="185" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="186" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="187" dependencies="" dependenciesKind=""/>
      <Unknown index="188" dependencies="" dependenciesKind=""/>
      <Unknown index="189" dependencies="" dependenciesKind=""/>
      <Unknown index="190" dependencies="" dependenciesKind=""/>
      <Unknown index="191" dependencies="" dependenciesKind=""/>
      <Unknown index="192" dependencies="" dependenciesKind=""/>
      <Unknown index="193" dependencies="" dependenciesKind=""/>
      <Unknown index="194" dependencies="" dependenciesKind=""/>
      <Unknown index="195" dependencies="" dependenciesKind=""/>
      <Unknown index="196" dependencies="" dependenciesKind=""/>
      <Unknown index="197" dependencies="" dependenciesKind=""/>
      <Unknown index="198" dependencies="" dependenciesKind=""/>
      <Unknown index="199" dependencies="" dependenciesKind=""/>
      <Unknown index="200" dependencies="" dependenciesKind=""/>
      <Unknown index="201" dependencies="" dependenciesKind=""/>
      <Unknown index="202" dependencies="" dependenciesKind=""/>
      <Unknown index="203" dependencies="" dependenciesKind=""/>
      <Unknown index="204" dependencies="" dependenciesKind=""/>
      <Unknown index="205" dependencies="" dependenciesKind=""/>
      <Unknown index="206" dependencies="" dependenciesKind=""/>
      <Unknown index="207" dependencies="" dependenciesKind=""/>
      <Unknown index="208" dependencies="" dependenciesKind=""/>
      <Unknown index="209" dependencies="" dependenciesKind=""/>
      <Unknown index="210" dependencies="" dependenciesKind=""/>
      <Unknown index="211" dependencies="" dependenciesKind=""/>
      <Unknown index="212" dependencies="" dependenciesKind=""/>
      <Unknown index="213" dependencies="" dependenciesKind=""/>
      <Unknown index="214" dependencies="" dependenciesKind=""/>
      <Unknown index="215" dependencies="" dependenciesKind=""/>
      <Unknown index="216" dependencies="" dependenciesKind=""/>
      <Unknown index="217" dependencies="" dependenciesKind=""/>
      <Unknown index="218" dependencies="" dependenciesKind=""/>
      <Unknown index="219" dependencies="" dependenciesKind=""/>
      <Unknown index="220" dependencies="" dependenciesKind=""/>
      <Unknown index="221" dependencies="" dependenciesKind=""/>
      <Unknown index="222" dependencies="" dependenciesKind=""/>
      <Unknown index="223" dependencies="" dependenciesKind=""/>
      <Unknown index="224" dependencies="" dependenciesKind=""/>
      <Unknown index="225" dependencies="" dependenciesKind=""/>
      <Unknown index="226" dependencies="" dependenciesKind=""/>
      <Unknown index="227" dependencies="" dependenciesKind=""/>
      <Unknown index="228" dependencies="" dependenciesKind=""/>
      <Unknown index="229" dependencies="" dependenciesKind=""/>
      <Unknown index="230" dependencies="" dependenciesKind=""/>
      <Unknown index="231" dependencies="" dependenciesKind=""/>
      <Unknown index="232" dependencies="" dependenciesKind=""/>
      <Unknown index="233" dependencies="" dependenciesKind=""/>
      <Unknown index="234" dependencies="" dependenciesKind=""/>
      <Unknown index="235" dependencies="" dependenciesKind=""/>
      <Unknown index="236" dependencies="" dependenciesKind=""/>
      <Unknown index="237" dependencies="" dependenciesKind=""/>
      <Unknown index="238" dependencies="" dependenciesKind=""/>
      <Unknown index="239" dependencies="" dependenciesKind=""/>
      <Unknown index="240" dependencies="" dependenciesKind=""/>
      <Unknown index="241" dependencies="" dependenciesKind=""/>
      <Unknown index="242" dependencies="" dependenciesKind=""/>
      <Unknown index="243" dependencies="" dependenciesKind=""/>
      <Unknown index="244" dependencies="" dependenciesKind=""/>
      <Unknown index="245" dependencies="" dependenciesKind=""/>
      <Unknown index="246" dependencies="" dependenciesKind=""/>
      <Unknown index="247" dependencies="" dependenciesKind=""/>
      <Unknown index="248" dependencies="" dependenciesKind=""/>
      <Unknown index="249" dependencies="" dependenciesKind=""/>
      <Unknown index="250" dependencies="" dependenciesKind=""/>
      <Unknown index="251" dependencies="" dependenciesKind=""/>
      <Unknown index="252" dependencies="" dependenciesKind=""/>
      <Unknown index="253" dependencies="" dependenciesKind=""/>
      <Unknown index="254" dependencies="" dependenciesKind=""/>
      <Unknown index="255" dependencies="" dependenciesKind=""/>
      <Unknown index="256" dependencies="" dependenciesKind=""/>
      <Unknown index="257" dependencies="" dependenciesKind=""/>
      <Unknown index="258" dependencies="" dependenciesKind=""/>
      <Unknown index="259" dependencies="" dependenciesKind=""/>
      <Unknown index="260" dependencies="" dependenciesKind=""/>
      <Unknown index="261" dependencies="" dependenciesKind=""/>
      <Unknown index="262" dependencies="" dependenciesKind=""/>
      <Unknown index="263" dependencies="" dependenciesKind=""/>
      <Unknown index="264" dependencies="" dependenciesKind=""/>
      <Unknown index="265" dependencies="" dependenciesKind=""/>
      <Unknown index="266" dependencies="" dependenciesKind=""/>
      <Unknown index="267" dependencies="" dependenciesKind=""/>
      <Unknown index="268" dependencies="" dependenciesKind=""/>
      <Unknown index="269" dependencies="" dependenciesKind=""/>
      <Unknown index="270" dependencies="" dependenciesKind=""/>
      <Unknown index="271" dependencies="" dependenciesKind=""/>
      <Unknown index="272" dependencies="" dependenciesKind=""/>
      <Unknown index="273" dependencies="" dependenciesKind=""/>
      <Unknown index="274" dependencies="" dependenciesKind=""/>
      <Unknown index="275" dependencies="" dependenciesKind=""/>
      <Unknown index="276" dependencies="" dependenciesKind=""/>
      <Unknown index="277" dependencies="" dependenciesKind=""/>
      <Unknown index="278" dependencies="" dependenciesKind=""/>
      <Unknown index="279" dependencies="" dependenciesKind=""/>
      <Unknown index="280" dependencies="" dependenciesKind=""/>
      <Unknown index="281" dependencies="" dependenciesKind=""/>
      <Unknown index="282" dependencies="" dependenciesKind=""/>
      <Unknown index="283" dependencies="" dependenciesKind=""/>
      <Unknown index="284" dependencies="" dependenciesKind=""/>
      <Unknown index="285" dependencies="" dependenciesKind=""/>
      <Unknown index="286" dependencies="" dependenciesKind=""/>
      <Unknown index="287" dependencies="" dependenciesKind=""/>
      <Unknown index="288" dependencies="" dependenciesKind=""/>
      <Unknown index="289" dependencies="" dependenciesKind=""/>
      <Unknown index="290" dependencies="" dependenciesKind=""/>
      <Unknown index="291" dependencies="" dependenciesKind=""/>
      <Unknown index="292" dependencies="" dependenciesKind=""/>
      <Unknown index="293" dependencies="" dependenciesKind=""/>
      <Unknown index="294" dependencies="" dependenciesKind=""/>
      <Unknown index="295" dependencies="" dependenciesKind=""/>
      <Unknown index="296" dependencies="" dependenciesKind=""/>
      <Unknown index="297" dependencies="" dependenciesKind=""/>
      <Unknown index="298" dependencies="" dependenciesKind=""/>
      <Unknown index="325" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="326" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="327" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="328" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="329" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="330" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="331" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="332" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="333" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="334" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="335" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="336" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="337" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="338" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="339" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="341" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="342" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="343" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="344" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="345" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="346" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="347" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="348" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="349" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="350" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="351" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="352" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="353" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="354" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="355" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="356" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="357" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="358" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="359" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="360" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="361" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="362" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="363" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="364" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="365" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="366" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="367" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="368" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="369" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="370" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="371" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="372" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="373" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="374" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="375" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="376" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="377" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="378" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="379" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="380" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="381" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="382" dependencies="72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 304 305 306 307 308 309 310 311 312 313 314 315 316 317 318 319 320 321 322 323 324" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
      <Unknown index="172"/>
      <Unknown index="173"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="180"/>
      <Unknown index="181"/>
      <Unknown index="182"/>
      <Unknown index="183"/>
      <Unknown index="184"/>
      <Unknown index="185"/>
      <Unknown index="186"/>
      <Unknown index="187"/>
      <Unknown index="188"/>
      <Unknown index="189"/>
      <Unknown index="190"/>
      <Unknown index="191"/>
      <Unknown index="192"/>
      <Unknown index="193"/>
      <Unknown index="194"/>
      <Unknown index="195"/>
      <Unknown index="196"/>
      <Unknown index="197"/>
      <Unknown index="198"/>
      <Unknown index="199"/>
      <Unknown index="200"/>
      <Unknown index="201"/>
      <Unknown index="202"/>
      <Unknown index="203"/>
      <Unknown index="204"/>
      <Unknown index="205"/>
      <Unknown index="206"/>
      <Unknown index="207"/>
      <Unknown index="208"/>
      <Unknown index="209"/>
      <Unknown index="210"/>
      <Unknown index="211"/>
      <Unknown index="212"/>
      <Unknown index="213"/>
      <Unknown index="214"/>
      <Unknown index="215"/>
      <Unknown index="216"/>
      <Unknown index="217"/>
      <Unknown index="218"/>
      <Unknown index="219"/>
      <Unknown index="220"/>
      <Unknown index="221"/>
      <Unknown index="222"/>
      <Unknown index="223"/>
      <Unknown index="224"/>
      <Unknown index="225"/>
      <Unknown index="226"/>
      <Unknown index="227"/>
      <Unknown index="228"/>
      <Unknown index="229"/>
      <Unknown index="230"/>
      <Unknown index="231"/>
      <Unknown index="232"/>
      <Unknown index="233"/>
      <Unknown index="234"/>
      <Unknown index="235"/>
      <Unknown index="236"/>
      <Unknown index="237"/>
      <Unknown index="238"/>
      <Unknown index="239"/>
      <Unknown index="240"/>
      <Unknown index="241"/>
      <Unknown index="242"/>
      <Unknown index="243"/>
      <Unknown index="244"/>
      <Unknown index="245"/>
      <Unknown index="246"/>
      <Unknown index="247"/>
      <Unknown index="248"/>
      <Unknown index="249"/>
      <Unknown index="250"/>
      <Unknown index="251"/>
      <Unknown index="252"/>
      <Unknown index="253"/>
      <Unknown index="254"/>
      <Unknown index="255"/>
      <Unknown index="256"/>
      <Unknown index="257"/>
      <Unknown index="258"/>
      <Unknown index="259"/>
      <Unknown index="260"/>
      <Unknown index="261"/>
      <Unknown index="262"/>
      <Unknown index="263"/>
      <Unknown index="264"/>
      <Unknown index="265"/>
      <Unknown index="266"/>
      <Unknown index="267"/>
      <Unknown index="268"/>
      <Unknown index="269"/>
      <Unknown index="270"/>
      <Unknown index="271"/>
      <Unknown index="272"/>
      <Unknown index="273"/>
      <Unknown index="274"/>
      <Unknown index="275"/>
      <Unknown index="276"/>
      <Unknown index="277"/>
      <Unknown index="278"/>
      <Unknown index="279"/>
      <Unknown index="280"/>
      <Unknown index="281"/>
      <Unknown index="282"/>
      <Unknown index="283"/>
      <Unknown index="284"/>
      <Unknown index="285"/>
      <Unknown index="286"/>
      <Unknown index="287"/>
      <Unknown index="288"/>
      <Unknown index="289"/>
      <Unknown index="290"/>
      <Unknown index="291"/>
      <Unknown index="292"/>
      <Unknown index="293"/>
      <Unknown index="294"/>
      <Unknown index="295"/>
      <Unknown index="296"/>
      <Unknown index="297"/>
      <Unknown index="298"/>
      <Unknown index="325"/>
      <Unknown index="326"/>
      <Unknown index="327"/>
      <Unknown index="328"/>
      <Unknown index="329"/>
      <Unknown index="330"/>
      <Unknown index="331"/>
      <Unknown index="332"/>
      <Unknown index="333"/>
      <Unknown index="334"/>
      <Unknown index="335"/>
      <Unknown index="336"/>
      <Unknown index="337"/>
      <Unknown index="338"/>
      <Unknown index="339"/>
      <Unknown index="341"/>
      <Unknown index="342"/>
      <Unknown index="343"/>
      <Unknown index="344"/>
      <Unknown index="345"/>
      <Unknown index="346"/>
      <Unknown index="347"/>
      <Unknown index="348"/>
      <Unknown index="349"/>
      <Unknown index="350"/>
      <Unknown index="351"/>
      <Unknown index="352"/>
      <Unknown index="353"/>
      <Unknown index="354"/>
      <Unknown index="355"/>
      <Unknown index="356"/>
      <Unknown index="357"/>
      <Unknown index="358"/>
      <Unknown index="359"/>
      <Unknown index="360"/>
      <Unknown index="361"/>
      <Unknown index="362"/>
      <Unknown index="363"/>
      <Unknown index="364"/>
      <Unknown index="365"/>
      <Unknown index="366"/>
      <Unknown index="367"/>
      <Unknown index="368"/>
      <Unknown index="369"/>
      <Unknown index="370"/>
      <Unknown index="371"/>
      <Unknown index="372"/>
      <Unknown index="373"/>
      <Unknown index="374"/>
      <Unknown index="375"/>
      <Unknown index="376"/>
      <Unknown index="377"/>
      <Unknown index="378"/>
      <Unknown index="379"/>
      <Unknown index="380"/>
      <Unknown index="381"/>
      <Unknown index="382"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="JointStateEstimator" guid="{151ad8cb-fb05-eb73-c62a-daf415aa6f61}" description="Joint position, velocity and acceleration estimation for a 7-joint arm: the decentralised EKF chain of Birjandi, Kühn, Haddadin (IROS 2019) fusing encoders with one accelerometer per link, its constant-jerk KF, and encoder-only baselines" version="0.1.0" generationTool="qddot fmi2 export layer" variableNamingConvention="structured">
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
    <ScalarVariable name="estimator" valueReference="0" description="Estimator: ekf (encoder + accelerometers, the paper's method) | kf (constant-jerk KF, encoder only) | fd (backward differences) | fd_butterworth | ca_kf | savitzky_golay | levant" causality="parameter" variability="fixed">
      <String start="ekf"/>
    </ScalarVariable>
    <ScalarVariable name="robot" valueReference="1" description="Kinematic chain (EKF): table_one | panda; a custom DH table goes in config_json" causality="parameter" variability="fixed">
      <String start="table_one"/>
    </ScalarVariable>
    <ScalarVariable name="config_json" valueReference="2" description="Complete estimator configuration as JSON (schema: estimator::EstimatorConfig); replaces every other parameter when not empty" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="calibration_file" valueReference="3" description="Path of a calibration file (JSON written by calibration) whose sensor poses and biases replace acc_pose[i].* and acc_bias[i].*; empty: use the parameters" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].d" valueReference="4" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].d" valueReference="5" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].d" valueReference="6" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].d" valueReference="7" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].d" valueReference="8" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.08"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].d" valueReference="9" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].d" valueReference="10" description="Mounting d_S (offset along the sensor z axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].theta" valueReference="11" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].theta" valueReference="12" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].theta" valueReference="13" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].theta" valueReference="14" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].theta" valueReference="15" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].theta" valueReference="16" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].theta" valueReference="17" description="Mounting θ_S (rotation about the sensor z axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].r" valueReference="18" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.08"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].r" valueReference="19" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].r" valueReference="20" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].r" valueReference="21" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].r" valueReference="22" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].r" valueReference="23" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].r" valueReference="24" description="Mounting r_S (offset along the link x axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[1].alpha" valueReference="25" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 1 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[2].alpha" valueReference="26" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 2 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[3].alpha" valueReference="27" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 3 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[4].alpha" valueReference="28" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 4 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[5].alpha" valueReference="29" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 5 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[6].alpha" valueReference="30" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 6 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_pose[7].alpha" valueReference="31" description="Mounting α_S (twist about the link x axis) of the accelerometer on link 7 (paper eq. 7)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[1].x" valueReference="32" description="Nominal bias of the x axis of the accelerometer on link 1 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[2].x" valueReference="33" description="Nominal bias of the x axis of the accelerometer on link 2 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[3].x" valueReference="34" description="Nominal bias of the x axis of the accelerometer on link 3 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[4].x" valueReference="35" description="Nominal bias of the x axis of the accelerometer on link 4 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[5].x" valueReference="36" description="Nominal bias of the x axis of the accelerometer on link 5 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[6].x" valueReference="37" description="Nominal bias of the x axis of the accelerometer on link 6 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[7].x" valueReference="38" description="Nominal bias of the x axis of the accelerometer on link 7 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[1].y" valueReference="39" description="Nominal bias of the y axis of the accelerometer on link 1 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[2].y" valueReference="40" description="Nominal bias of the y axis of the accelerometer on link 2 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[3].y" valueReference="41" description="Nominal bias of the y axis of the accelerometer on link 3 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[4].y" valueReference="42" description="Nominal bias of the y axis of the accelerometer on link 4 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[5].y" valueReference="43" description="Nominal bias of the y axis of the accelerometer on link 5 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[6].y" valueReference="44" description="Nominal bias of the y axis of the accelerometer on link 6 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[7].y" valueReference="45" description="Nominal bias of the y axis of the accelerometer on link 7 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[1].z" valueReference="46" description="Nominal bias of the z axis of the accelerometer on link 1 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[2].z" valueReference="47" description="Nominal bias of the z axis of the accelerometer on link 2 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[3].z" valueReference="48" description="Nominal bias of the z axis of the accelerometer on link 3 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[4].z" valueReference="49" description="Nominal bias of the z axis of the accelerometer on link 4 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[5].z" valueReference="50" description="Nominal bias of the z axis of the accelerometer on link 5 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[6].z" valueReference="51" description="Nominal bias of the z axis of the accelerometer on link 6 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_bias[7].z" valueReference="52" description="Nominal bias of the z axis of the accelerometer on link 7 (initial estimate with bias states)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_q" valueReference="53" description="Encoder noise standard deviation (R of the q row)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0002876213977285577"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_a" valueReference="54" description="Accelerometer noise standard deviation per axis (R of the accelerometer rows)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.054"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_lag" valueReference="55" description="Time constant of the encoder low-pass modelled in the measurement row (0: off)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0005305164769729845"/>
    </ScalarVariable>
    <ScalarVariable name="snap_density" valueReference="56" description="White-snap density S of the EKF's constant-jerk model (Q)" causality="parameter" variability="fixed">
      <Real unit="rad2/s7" start="3000.0"/>
    </ScalarVariable>
    <ScalarVariable name="kf_snap_density" valueReference="57" description="White-snap density S of the constant-jerk KF" causality="parameter" variability="fixed">
      <Real unit="rad2/s7" start="3000.0"/>
    </ScalarVariable>
    <ScalarVariable name="bias_random_walk_density" valueReference="58" description="Random-walk density of the accelerometer bias states" causality="parameter" variability="fixed">
      <Real unit="m2/s5" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="bias_states" valueReference="59" description="Estimate accelerometer biases online as random walks (tracks the temperature drift)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.q" valueReference="60" description="Initial standard deviation of q" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.qd" valueReference="61" description="Initial standard deviation of q̇" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.qdd" valueReference="62" description="Initial standard deviation of q̈" causality="parameter" variability="fixed">
      <Real unit="rad/s2" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.qddd" valueReference="63" description="Initial standard deviation of the jerk" causality="parameter" variability="fixed">
      <Real unit="rad/s3" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_std.bias" valueReference="64" description="Initial standard deviation of the bias states" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="butterworth.velocity_cutoff" valueReference="65" description="fd_butterworth: cut-off of the velocity filter" causality="parameter" variability="fixed">
      <Real unit="Hz" start="40.0"/>
    </ScalarVariable>
    <ScalarVariable name="butterworth.acceleration_cutoff" valueReference="66" description="fd_butterworth: cut-off of the acceleration filter" causality="parameter" variability="fixed">
      <Real unit="Hz" start="25.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[1]" valueReference="67" description="Measured link position of joint 1 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[2]" valueReference="68" description="Measured link position of joint 2 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[3]" valueReference="69" description="Measured link position of joint 3 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[4]" valueReference="70" description="Measured link position of joint 4 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="-1.3"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[5]" valueReference="71" description="Measured link position of joint 5 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[6]" valueReference="72" description="Measured link position of joint 6 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[7]" valueReference="73" description="Measured link position of joint 7 (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].x" valueReference="74" description="Accelerometer on link 1, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].x" valueReference="75" description="Accelerometer on link 2, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].x" valueReference="76" description="Accelerometer on link 3, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].x" valueReference="77" description="Accelerometer on link 4, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].x" valueReference="78" description="Accelerometer on link 5, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].x" valueReference="79" description="Accelerometer on link 6, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].x" valueReference="80" description="Accelerometer on link 7, x axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].y" valueReference="81" description="Accelerometer on link 1, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].y" valueReference="82" description="Accelerometer on link 2, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].y" valueReference="83" description="Accelerometer on link 3, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].y" valueReference="84" description="Accelerometer on link 4, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].y" valueReference="85" description="Accelerometer on link 5, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].y" valueReference="86" description="Accelerometer on link 6, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].y" valueReference="87" description="Accelerometer on link 7, y axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].z" valueReference="88" description="Accelerometer on link 1, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].z" valueReference="89" description="Accelerometer on link 2, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].z" valueReference="90" description="Accelerometer on link 3, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].z" valueReference="91" description="Accelerometer on link 4, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].z" valueReference="92" description="Accelerometer on link 5, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].z" valueReference="93" description="Accelerometer on link 6, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].z" valueReference="94" description="Accelerometer on link 7, z axis of the sensor frame (NaN/Inf: update skipped)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[1]" valueReference="95" description="Estimated link position, joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[2]" valueReference="96" description="Estimated link position, joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[3]" valueReference="97" description="Estimated link position, joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[4]" valueReference="98" description="Estimated link position, joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[5]" valueReference="99" description="Estimated link position, joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[6]" valueReference="100" description="Estimated link position, joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_hat[7]" valueReference="101" description="Estimated link position, joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[1]" valueReference="102" description="Estimated link velocity, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[2]" valueReference="103" description="Estimated link velocity, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[3]" valueReference="104" description="Estimated link velocity, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[4]" valueReference="105" description="Estimated link velocity, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[5]" valueReference="106" description="Estimated link velocity, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[6]" valueReference="107" description="Estimated link velocity, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_hat[7]" valueReference="108" description="Estimated link velocity, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[1]" valueReference="109" description="Estimated link acceleration, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[2]" valueReference="110" description="Estimated link acceleration, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[3]" valueReference="111" description="Estimated link acceleration, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[4]" valueReference="112" description="Estimated link acceleration, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[5]" valueReference="113" description="Estimated link acceleration, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[6]" valueReference="114" description="Estimated link acceleration, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_hat[7]" valueReference="115" description="Estimated link acceleration, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[1]" valueReference="116" description="Standard deviation of the position estimate, joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[2]" valueReference="117" description="Standard deviation of the position estimate, joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[3]" valueReference="118" description="Standard deviation of the position estimate, joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[4]" valueReference="119" description="Standard deviation of the position estimate, joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[5]" valueReference="120" description="Standard deviation of the position estimate, joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[6]" valueReference="121" description="Standard deviation of the position estimate, joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_std[7]" valueReference="122" description="Standard deviation of the position estimate, joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[1]" valueReference="123" description="Standard deviation of the velocity estimate, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[2]" valueReference="124" description="Standard deviation of the velocity estimate, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[3]" valueReference="125" description="Standard deviation of the velocity estimate, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[4]" valueReference="126" description="Standard deviation of the velocity estimate, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[5]" valueReference="127" description="Standard deviation of the velocity estimate, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[6]" valueReference="128" description="Standard deviation of the velocity estimate, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_std[7]" valueReference="129" description="Standard deviation of the velocity estimate, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[1]" valueReference="130" description="Standard deviation of the acceleration estimate, joint 1" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[2]" valueReference="131" description="Standard deviation of the acceleration estimate, joint 2" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[3]" valueReference="132" description="Standard deviation of the acceleration estimate, joint 3" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[4]" valueReference="133" description="Standard deviation of the acceleration estimate, joint 4" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[5]" valueReference="134" description="Standard deviation of the acceleration estimate, joint 5" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[6]" valueReference="135" description="Standard deviation of the acceleration estimate, joint 6" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_std[7]" valueReference="136" description="Standard deviation of the acceleration estimate, joint 7" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[1].x" valueReference="137" description="Estimated bias of the x axis of the accelerometer on link 1" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[2].x" valueReference="138" description="Estimated bias of the x axis of the accelerometer on link 2" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[3].x" valueReference="139" description="Estimated bias of the x axis of the accelerometer on link 3" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[4].x" valueReference="140" description="Estimated bias of the x axis of the accelerometer on link 4" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[5].x" valueReference="141" description="Estimated bias of the x axis of the accelerometer on link 5" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[6].x" valueReference="142" description="Estimated bias of the x axis of the accelerometer on link 6" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[7].x" valueReference="143" description="Estimated bias of the x axis of the accelerometer on link 7" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[1].y" valueReference="144" description="Estimated bias of the y axis of the accelerometer on link 1" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[2].y" valueReference="145" description="Estimated bias of the y axis of the accelerometer on link 2" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[3].y" valueReference="146" description="Estimated bias of the y axis of the accelerometer on link 3" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[4].y" valueReference="147" description="Estimated bias of the y axis of the accelerometer on link 4" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[5].y" valueReference="148" description="Estimated bias of the y axis of the accelerometer on link 5" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[6].y" valueReference="149" description="Estimated bias of the y axis of the accelerometer on link 6" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[7].y" valueReference="150" description="Estimated bias of the y axis of the accelerometer on link 7" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[1].z" valueReference="151" description="Estimated bias of the z axis of the accelerometer on link 1" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[2].z" valueReference="152" description="Estimated bias of the z axis of the accelerometer on link 2" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[3].z" valueReference="153" description="Estimated bias of the z axis of the accelerometer on link 3" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[4].z" valueReference="154" description="Estimated bias of the z axis of the accelerometer on link 4" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[5].z" valueReference="155" description="Estimated bias of the z axis of the accelerometer on link 5" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[6].z" valueReference="156" description="Estimated bias of the z axis of the accelerometer on link 6" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="bias_hat[7].z" valueReference="157" description="Estimated bias of the z axis of the accelerometer on link 7" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="skipped_updates" valueReference="158" description="Sensor updates skipped so far because of non-finite readings (all joints)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="resets" valueReference="159" description="Joint filters re-initialised so far (divergence or numeric failure)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="96" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="97" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="98" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="99" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="100" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="101" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="102" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="103" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="104" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="105" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="106" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="107" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="108" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="109" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="110" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="111" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="112" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="113" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="114" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="115" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="116" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="117" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="118" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="119" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="120" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="121" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="122" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="123" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="124" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="125" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="126" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="127" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="128" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="129" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="130" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="131" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="132" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="133" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="134" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="135" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="136" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="137" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="138" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="139" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="140" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="141" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="142" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="143" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="144" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="145" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="146" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="147" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="148" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="149" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="150" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="151" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="152" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="153" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="154" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="155" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="156" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="157" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="158" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="159" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="160" dependencies="68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

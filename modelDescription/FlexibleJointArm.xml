<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleJointArm" guid="{2df09d25-b41f-0b8c-fc07-705200aefb0e}" description="7-DoF flexible-joint arm (Spong's model) with motor-side joint control, motor encoders, joint torque sensors and one ADXL326 accelerometer per link" version="0.1.0" generationTool="qddot fmi2 export layer" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="FlexibleJointArm" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
    </Unit>
    <Unit name="degC">
      <BaseUnit K="1" offset="273.15"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="PlantRobot" description="The arm">
      <Enumeration>
        <Item name="table_one" value="1" description="the paper's Table I arm (LWR4+-like)"/>
        <Item name="panda" value="2" description="Franka Emika Panda (Gaz et al. 2019)"/>
        <Item name="custom" value="3" description="the instance's own robot (the one this FMU was packed for)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Integrator" description="The internal integrator">
      <Enumeration>
        <Item name="velocity_verlet" value="1" description="velocity Verlet with a velocity predictor: second order, one ABA per step"/>
        <Item name="symplectic_euler" value="2" description="semi-implicit Euler: first order, one ABA per step"/>
        <Item name="rk4" value="3" description="classical fourth-order Runge-Kutta: four ABAs per step"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Feedforward" description="The joint controller's feed-forward">
      <Enumeration>
        <Item name="none" value="1" description="no feed-forward: the desired joint torque is 0"/>
        <Item name="gravity" value="2" description="gravity compensation g(q_d)"/>
        <Item name="inverse_dynamics" value="3" description="rigid inverse dynamics M(q_d) qdd_d + C qd_d + g(q_d), plus B qdd_d on the motor"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FaultSensor" description="The sensor of a link a fault hits">
      <Enumeration>
        <Item name="acc" value="1" description="the accelerometer (all three axes)"/>
        <Item name="gyro" value="2" description="the gyroscope (all three axes; needs gyro.enabled = true)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FaultKind" description="What a sensor fault does">
      <Enumeration>
        <Item name="none" value="1" description="no fault"/>
        <Item name="stuck" value="2" description="the reading holds its value of the fault's time from then on"/>
        <Item name="bias_step" value="3" description="size (m/s2 on the accelerometer, rad/s on the gyro) is added from the fault's time on"/>
        <Item name="dropout" value="4" description="the reading is NaN from the fault's time on"/>
        <Item name="noise_burst" value="5" description="the white noise is multiplied by size from the fault's time for its duration"/>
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
    <ScalarVariable name="robot" valueReference="0" description="Arm: table_one (the paper's Table I, LWR4+-like) | panda (Franka Emika Panda, Gaz et al. 2019)" causality="parameter" variability="fixed">
      <Enumeration declaredType="PlantRobot" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="1" description="Seed of every random source (sensor noise, seeded biases and drifts)" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="config_json" valueReference="2" description="Complete plant configuration as JSON (schema: plant::PlantConfig); replaces every other parameter when not empty" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="internal_step" valueReference="3" description="Internal integration step (1e-6 s ≤ h ≤ 1e-4 s); a communication step of any length is integrated in internal steps on the grid t0 + k·h, with shorter pieces where it starts or ends between grid points" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="integrator" valueReference="4" description="Internal integrator: velocity_verlet (default) | symplectic_euler | rk4" causality="parameter" variability="fixed">
      <Enumeration declaredType="Integrator" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="initial_q[1]" valueReference="5" description="Initial link position (the arm starts at rest in equilibrium there), joint 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_q[2]" valueReference="6" description="Initial link position (the arm starts at rest in equilibrium there), joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="initial_q[3]" valueReference="7" description="Initial link position (the arm starts at rest in equilibrium there), joint 3" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_q[4]" valueReference="8" description="Initial link position (the arm starts at rest in equilibrium there), joint 4" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.3"/>
    </ScalarVariable>
    <ScalarVariable name="initial_q[5]" valueReference="9" description="Initial link position (the arm starts at rest in equilibrium there), joint 5" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_q[6]" valueReference="10" description="Initial link position (the arm starts at rest in equilibrium there), joint 6" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="initial_q[7]" valueReference="11" description="Initial link position (the arm starts at rest in equilibrium there), joint 7" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1]" valueReference="12" description="Joint stiffness K, joint 1" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[2]" valueReference="13" description="Joint stiffness K, joint 2" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[3]" valueReference="14" description="Joint stiffness K, joint 3" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[4]" valueReference="15" description="Joint stiffness K, joint 4" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[5]" valueReference="16" description="Joint stiffness K, joint 5" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[6]" valueReference="17" description="Joint stiffness K, joint 6" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="K[7]" valueReference="18" description="Joint stiffness K, joint 7" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="damping_ratio" valueReference="19" description="Modal damping ratio ζ of the joints: D = 2ζ√(K μ), μ the reduced motor/link inertia" causality="parameter" variability="fixed">
      <Real unit="1" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="friction.enabled" valueReference="20" description="Motor friction on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[1]" valueReference="21" description="Viscous motor friction, joint 1" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="14.4"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[2]" valueReference="22" description="Viscous motor friction, joint 2" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="14.4"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[3]" valueReference="23" description="Viscous motor friction, joint 3" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="8.181818181818183"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[4]" valueReference="24" description="Viscous motor friction, joint 4" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="8.181818181818183"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[5]" valueReference="25" description="Viscous motor friction, joint 5" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="8.181818181818183"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[6]" valueReference="26" description="Viscous motor friction, joint 6" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="3.1090909090909093"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[7]" valueReference="27" description="Viscous motor friction, joint 7" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="3.1090909090909093"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[1]" valueReference="28" description="Coulomb motor friction, joint 1" causality="parameter" variability="fixed">
      <Real unit="N.m" start="11.6"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[2]" valueReference="29" description="Coulomb motor friction, joint 2" causality="parameter" variability="fixed">
      <Real unit="N.m" start="11.6"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[3]" valueReference="30" description="Coulomb motor friction, joint 3" causality="parameter" variability="fixed">
      <Real unit="N.m" start="6.590909090909092"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[4]" valueReference="31" description="Coulomb motor friction, joint 4" causality="parameter" variability="fixed">
      <Real unit="N.m" start="6.590909090909092"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[5]" valueReference="32" description="Coulomb motor friction, joint 5" causality="parameter" variability="fixed">
      <Real unit="N.m" start="6.590909090909092"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[6]" valueReference="33" description="Coulomb motor friction, joint 6" causality="parameter" variability="fixed">
      <Real unit="N.m" start="2.5045454545454544"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[7]" valueReference="34" description="Coulomb motor friction, joint 7" causality="parameter" variability="fixed">
      <Real unit="N.m" start="2.5045454545454544"/>
    </ScalarVariable>
    <ScalarVariable name="controller.enabled" valueReference="35" description="Motor-side joint controller on (off: τ_m = 0)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kp[1]" valueReference="36" description="Proportional gain on the motor position, joint 1" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="3000.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kp[2]" valueReference="37" description="Proportional gain on the motor position, joint 2" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="3000.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kp[3]" valueReference="38" description="Proportional gain on the motor position, joint 3" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="2000.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kp[4]" valueReference="39" description="Proportional gain on the motor position, joint 4" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="2000.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kp[5]" valueReference="40" description="Proportional gain on the motor position, joint 5" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kp[6]" valueReference="41" description="Proportional gain on the motor position, joint 6" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kp[7]" valueReference="42" description="Proportional gain on the motor position, joint 7" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="500.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kd[1]" valueReference="43" description="Derivative gain on the motor velocity, joint 1" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="120.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kd[2]" valueReference="44" description="Derivative gain on the motor velocity, joint 2" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="120.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kd[3]" valueReference="45" description="Derivative gain on the motor velocity, joint 3" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="80.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kd[4]" valueReference="46" description="Derivative gain on the motor velocity, joint 4" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="80.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kd[5]" valueReference="47" description="Derivative gain on the motor velocity, joint 5" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="40.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kd[6]" valueReference="48" description="Derivative gain on the motor velocity, joint 6" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.kd[7]" valueReference="49" description="Derivative gain on the motor velocity, joint 7" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="controller.feedforward" valueReference="50" description="Controller feed-forward: none | gravity | inverse_dynamics" causality="parameter" variability="fixed">
      <Enumeration declaredType="Feedforward" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.bits" valueReference="51" description="Motor encoder resolution in bits over 2π" causality="parameter" variability="fixed">
      <Integer start="16"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.noise_lsb" valueReference="52" description="Encoder noise standard deviation in LSB" causality="parameter" variability="fixed">
      <Real unit="1" start="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.cutoff" valueReference="53" description="Encoder first-order low-pass cut-off" causality="parameter" variability="fixed">
      <Real unit="Hz" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.noise" valueReference="54" description="Encoder noise on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.filter" valueReference="55" description="Encoder low-pass on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.quantization" valueReference="56" description="Encoder quantisation on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.saturation" valueReference="57" description="Encoder saturation to ±π on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="torque_sensor.sigma" valueReference="58" description="Joint torque sensor noise standard deviation" causality="parameter" variability="fixed">
      <Real unit="N.m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="torque_sensor.noise" valueReference="59" description="Joint torque sensor noise on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[1].d" valueReference="60" description="Nominal mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[2].d" valueReference="61" description="Nominal mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27244265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[3].d" valueReference="62" description="Nominal mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27244265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[4].d" valueReference="63" description="Nominal mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27244265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[5].d" valueReference="64" description="Nominal mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="m" start="0.26575364531836626"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[6].d" valueReference="65" description="Nominal mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[7].d" valueReference="66" description="Nominal mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="m" start="0.08"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[1].theta" valueReference="67" description="Nominal mounting θ_S (rotation about the sensor z axis), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[2].theta" valueReference="68" description="Nominal mounting θ_S (rotation about the sensor z axis), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[3].theta" valueReference="69" description="Nominal mounting θ_S (rotation about the sensor z axis), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[4].theta" valueReference="70" description="Nominal mounting θ_S (rotation about the sensor z axis), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[5].theta" valueReference="71" description="Nominal mounting θ_S (rotation about the sensor z axis), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[6].theta" valueReference="72" description="Nominal mounting θ_S (rotation about the sensor z axis), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[7].theta" valueReference="73" description="Nominal mounting θ_S (rotation about the sensor z axis), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[1].r" valueReference="74" description="Nominal mounting r_S (offset along the link x axis), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.105"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[2].r" valueReference="75" description="Nominal mounting r_S (offset along the link x axis), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[3].r" valueReference="76" description="Nominal mounting r_S (offset along the link x axis), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[4].r" valueReference="77" description="Nominal mounting r_S (offset along the link x axis), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[5].r" valueReference="78" description="Nominal mounting r_S (offset along the link x axis), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[6].r" valueReference="79" description="Nominal mounting r_S (offset along the link x axis), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[7].r" valueReference="80" description="Nominal mounting r_S (offset along the link x axis), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[1].alpha" valueReference="81" description="Nominal mounting α_S (twist about the link x axis), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[2].alpha" valueReference="82" description="Nominal mounting α_S (twist about the link x axis), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.3951358332893844"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[3].alpha" valueReference="83" description="Nominal mounting α_S (twist about the link x axis), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.3172531470953057"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[4].alpha" valueReference="84" description="Nominal mounting α_S (twist about the link x axis), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.746456820300409"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[5].alpha" valueReference="85" description="Nominal mounting α_S (twist about the link x axis), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.289626326416521"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[6].alpha" valueReference="86" description="Nominal mounting α_S (twist about the link x axis), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="acc_nominal[7].alpha" valueReference="87" description="Nominal mounting α_S (twist about the link x axis), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="rad" start="-0.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[1].d" valueReference="88" description="True mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="m" start="0.203"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[2].d" valueReference="89" description="True mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27044265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[3].d" valueReference="90" description="True mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="m" start="0.27644265451650557"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[4].d" valueReference="91" description="True mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="m" start="0.26944265451650556"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[5].d" valueReference="92" description="True mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="m" start="0.26775364531836626"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[6].d" valueReference="93" description="True mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="m" start="0.046"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[7].d" valueReference="94" description="True mounting d_S (offset along the sensor z axis, paper eq. 7), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="m" start="0.081"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[1].theta" valueReference="95" description="True mounting θ_S (rotation about the sensor z axis), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.026179938779914945"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[2].theta" valueReference="96" description="True mounting θ_S (rotation about the sensor z axis), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="-0.03490658503988659"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[3].theta" valueReference="97" description="True mounting θ_S (rotation about the sensor z axis), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.017453292519943295"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[4].theta" valueReference="98" description="True mounting θ_S (rotation about the sensor z axis), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.04363323129985824"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[5].theta" valueReference="99" description="True mounting θ_S (rotation about the sensor z axis), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="rad" start="-0.026179938779914945"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[6].theta" valueReference="100" description="True mounting θ_S (rotation about the sensor z axis), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.008726646259971648"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[7].theta" valueReference="101" description="True mounting θ_S (rotation about the sensor z axis), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="rad" start="-0.017453292519943295"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[1].r" valueReference="102" description="True mounting r_S (offset along the link x axis), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.107"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[2].r" valueReference="103" description="True mounting r_S (offset along the link x axis), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="m" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[3].r" valueReference="104" description="True mounting r_S (offset along the link x axis), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="m" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[4].r" valueReference="105" description="True mounting r_S (offset along the link x axis), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.003"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[5].r" valueReference="106" description="True mounting r_S (offset along the link x axis), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="m" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[6].r" valueReference="107" description="True mounting r_S (offset along the link x axis), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="m" start="0.199"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[7].r" valueReference="108" description="True mounting r_S (offset along the link x axis), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="m" start="0.202"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[1].alpha" valueReference="109" description="True mounting α_S (twist about the link x axis), accelerometer on link 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.583886296184854"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[2].alpha" valueReference="110" description="True mounting α_S (twist about the link x axis), accelerometer on link 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.382045863899427"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[3].alpha" valueReference="111" description="True mounting α_S (twist about the link x axis), accelerometer on link 3" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.2997998545753626"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[4].alpha" valueReference="112" description="True mounting α_S (twist about the link x axis), accelerometer on link 4" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.7377301740404374"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[5].alpha" valueReference="113" description="True mounting α_S (twist about the link x axis), accelerometer on link 5" causality="parameter" variability="fixed">
      <Real unit="rad" start="-2.2808996801565495"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[6].alpha" valueReference="114" description="True mounting α_S (twist about the link x axis), accelerometer on link 6" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.6057029118347832"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[7].alpha" valueReference="115" description="True mounting α_S (twist about the link x axis), accelerometer on link 7" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.026179938779914945"/>
    </ScalarVariable>
    <ScalarVariable name="acc.zero_g_voltage" valueReference="116" description="ADXL326 0 g output level" causality="parameter" variability="fixed">
      <Real unit="V" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="acc.sensitivity" valueReference="117" description="ADXL326 sensitivity in V/g" causality="parameter" variability="fixed">
      <Real start="0.057"/>
    </ScalarVariable>
    <ScalarVariable name="acc.sensitivity_tempco" valueReference="118" description="Sensitivity temperature coefficient per °C (1e-4 = 0.01 %/°C)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="acc.offset_drift" valueReference="119" description="0 g offset drift magnitude in g per °C (1e-3 = 1 mg/°C), signs per axis drawn from the seed" causality="parameter" variability="fixed">
      <Real start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="acc.bias_max" valueReference="120" description="Bound of the constant 25 °C bias in g, values per axis drawn uniformly from the seed" causality="parameter" variability="fixed">
      <Real start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="acc.noise_density.x" valueReference="121" description="Noise density of the x axis in g/√Hz" causality="parameter" variability="fixed">
      <Real start="0.0003"/>
    </ScalarVariable>
    <ScalarVariable name="acc.noise_density.y" valueReference="122" description="Noise density of the y axis in g/√Hz" causality="parameter" variability="fixed">
      <Real start="0.0003"/>
    </ScalarVariable>
    <ScalarVariable name="acc.noise_density.z" valueReference="123" description="Noise density of the z axis in g/√Hz" causality="parameter" variability="fixed">
      <Real start="0.00035"/>
    </ScalarVariable>
    <ScalarVariable name="acc.cutoff" valueReference="124" description="Second-order low-pass cut-off of the accelerometer" causality="parameter" variability="fixed">
      <Real unit="Hz" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc.range" valueReference="125" description="Measurement range ± in g" causality="parameter" variability="fixed">
      <Real start="16.0"/>
    </ScalarVariable>
    <ScalarVariable name="acc.noise" valueReference="126" description="Accelerometer white noise on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="acc.filter" valueReference="127" description="Accelerometer low-pass on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="acc.temperature_effects" valueReference="128" description="Accelerometer temperature effects (sensitivity change, offset drift) on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="acc.bias" valueReference="129" description="Accelerometer constant bias on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="acc.saturation" valueReference="130" description="Accelerometer saturation to the range on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.varying" valueReference="131" description="Sensor temperature varies as mean + amplitude·sin(ω t) (paper eq. 11); held at the mean when false" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.mean" valueReference="132" description="Mean sensor temperature" causality="parameter" variability="fixed">
      <Real unit="degC" start="25.0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.amplitude" valueReference="133" description="Amplitude of the temperature cycle" causality="parameter" variability="fixed">
      <Real unit="K" start="25.0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.angular_frequency" valueReference="134" description="Angular frequency ω of the temperature cycle" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[1].bias_x" valueReference="135" description="True 25 °C bias of the x axis of the accelerometer on link 1 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[2].bias_x" valueReference="136" description="True 25 °C bias of the x axis of the accelerometer on link 2 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[3].bias_x" valueReference="137" description="True 25 °C bias of the x axis of the accelerometer on link 3 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[4].bias_x" valueReference="138" description="True 25 °C bias of the x axis of the accelerometer on link 4 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[5].bias_x" valueReference="139" description="True 25 °C bias of the x axis of the accelerometer on link 5 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[6].bias_x" valueReference="140" description="True 25 °C bias of the x axis of the accelerometer on link 6 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[7].bias_x" valueReference="141" description="True 25 °C bias of the x axis of the accelerometer on link 7 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[1].bias_y" valueReference="142" description="True 25 °C bias of the y axis of the accelerometer on link 1 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[2].bias_y" valueReference="143" description="True 25 °C bias of the y axis of the accelerometer on link 2 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[3].bias_y" valueReference="144" description="True 25 °C bias of the y axis of the accelerometer on link 3 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[4].bias_y" valueReference="145" description="True 25 °C bias of the y axis of the accelerometer on link 4 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[5].bias_y" valueReference="146" description="True 25 °C bias of the y axis of the accelerometer on link 5 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[6].bias_y" valueReference="147" description="True 25 °C bias of the y axis of the accelerometer on link 6 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[7].bias_y" valueReference="148" description="True 25 °C bias of the y axis of the accelerometer on link 7 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[1].bias_z" valueReference="149" description="True 25 °C bias of the z axis of the accelerometer on link 1 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[2].bias_z" valueReference="150" description="True 25 °C bias of the z axis of the accelerometer on link 2 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[3].bias_z" valueReference="151" description="True 25 °C bias of the z axis of the accelerometer on link 3 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[4].bias_z" valueReference="152" description="True 25 °C bias of the z axis of the accelerometer on link 4 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[5].bias_z" valueReference="153" description="True 25 °C bias of the z axis of the accelerometer on link 5 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[6].bias_z" valueReference="154" description="True 25 °C bias of the z axis of the accelerometer on link 6 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc_true[7].bias_z" valueReference="155" description="True 25 °C bias of the z axis of the accelerometer on link 7 (what calibration should find)" causality="calculatedParameter" variability="fixed">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[1]" valueReference="156" description="Desired link position, joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[2]" valueReference="157" description="Desired link position, joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[3]" valueReference="158" description="Desired link position, joint 3" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[4]" valueReference="159" description="Desired link position, joint 4" causality="input" variability="continuous">
      <Real unit="rad" start="-1.3"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[5]" valueReference="160" description="Desired link position, joint 5" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[6]" valueReference="161" description="Desired link position, joint 6" causality="input" variability="continuous">
      <Real unit="rad" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[7]" valueReference="162" description="Desired link position, joint 7" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[1]" valueReference="163" description="Desired link velocity (controller feed-forward), joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[2]" valueReference="164" description="Desired link velocity (controller feed-forward), joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[3]" valueReference="165" description="Desired link velocity (controller feed-forward), joint 3" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[4]" valueReference="166" description="Desired link velocity (controller feed-forward), joint 4" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[5]" valueReference="167" description="Desired link velocity (controller feed-forward), joint 5" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[6]" valueReference="168" description="Desired link velocity (controller feed-forward), joint 6" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[7]" valueReference="169" description="Desired link velocity (controller feed-forward), joint 7" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[1]" valueReference="170" description="Desired link acceleration (controller feed-forward), joint 1" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[2]" valueReference="171" description="Desired link acceleration (controller feed-forward), joint 2" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[3]" valueReference="172" description="Desired link acceleration (controller feed-forward), joint 3" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[4]" valueReference="173" description="Desired link acceleration (controller feed-forward), joint 4" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[5]" valueReference="174" description="Desired link acceleration (controller feed-forward), joint 5" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[6]" valueReference="175" description="Desired link acceleration (controller feed-forward), joint 6" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[7]" valueReference="176" description="Desired link acceleration (controller feed-forward), joint 7" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[1]" valueReference="177" description="External joint torque on the link side, joint 1" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[2]" valueReference="178" description="External joint torque on the link side, joint 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[3]" valueReference="179" description="External joint torque on the link side, joint 3" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[4]" valueReference="180" description="External joint torque on the link side, joint 4" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[5]" valueReference="181" description="External joint torque on the link side, joint 5" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[6]" valueReference="182" description="External joint torque on the link side, joint 6" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[7]" valueReference="183" description="External joint torque on the link side, joint 7" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[1]" valueReference="184" description="Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9), joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[2]" valueReference="185" description="Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9), joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[3]" valueReference="186" description="Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9), joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[4]" valueReference="187" description="Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9), joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[5]" valueReference="188" description="Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9), joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[6]" valueReference="189" description="Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9), joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[7]" valueReference="190" description="Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9), joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_meas[1]" valueReference="191" description="Measured motor position (encoder), joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_meas[2]" valueReference="192" description="Measured motor position (encoder), joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_meas[3]" valueReference="193" description="Measured motor position (encoder), joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_meas[4]" valueReference="194" description="Measured motor position (encoder), joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_meas[5]" valueReference="195" description="Measured motor position (encoder), joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_meas[6]" valueReference="196" description="Measured motor position (encoder), joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_meas[7]" valueReference="197" description="Measured motor position (encoder), joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tau_J_meas[1]" valueReference="198" description="Measured joint torque, joint 1" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_J_meas[2]" valueReference="199" description="Measured joint torque, joint 2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_J_meas[3]" valueReference="200" description="Measured joint torque, joint 3" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_J_meas[4]" valueReference="201" description="Measured joint torque, joint 4" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_J_meas[5]" valueReference="202" description="Measured joint torque, joint 5" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_J_meas[6]" valueReference="203" description="Measured joint torque, joint 6" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_J_meas[7]" valueReference="204" description="Measured joint torque, joint 7" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].x" valueReference="205" description="Accelerometer on link 1, x axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].x" valueReference="206" description="Accelerometer on link 2, x axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].x" valueReference="207" description="Accelerometer on link 3, x axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].x" valueReference="208" description="Accelerometer on link 4, x axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].x" valueReference="209" description="Accelerometer on link 5, x axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].x" valueReference="210" description="Accelerometer on link 6, x axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].x" valueReference="211" description="Accelerometer on link 7, x axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].y" valueReference="212" description="Accelerometer on link 1, y axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].y" valueReference="213" description="Accelerometer on link 2, y axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].y" valueReference="214" description="Accelerometer on link 3, y axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].y" valueReference="215" description="Accelerometer on link 4, y axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].y" valueReference="216" description="Accelerometer on link 5, y axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].y" valueReference="217" description="Accelerometer on link 6, y axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].y" valueReference="218" description="Accelerometer on link 7, y axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[1].z" valueReference="219" description="Accelerometer on link 1, z axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[2].z" valueReference="220" description="Accelerometer on link 2, z axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[3].z" valueReference="221" description="Accelerometer on link 3, z axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[4].z" valueReference="222" description="Accelerometer on link 4, z axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[5].z" valueReference="223" description="Accelerometer on link 5, z axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[6].z" valueReference="224" description="Accelerometer on link 6, z axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="acc[7].z" valueReference="225" description="Accelerometer on link 7, z axis of the sensor frame: specific force read back with the nominal figures" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="226" description="True link position (for scoring), joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="227" description="True link position (for scoring), joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="228" description="True link position (for scoring), joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="229" description="True link position (for scoring), joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[5]" valueReference="230" description="True link position (for scoring), joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[6]" valueReference="231" description="True link position (for scoring), joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q[7]" valueReference="232" description="True link position (for scoring), joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd[1]" valueReference="233" description="True link velocity (for scoring), joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[2]" valueReference="234" description="True link velocity (for scoring), joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[3]" valueReference="235" description="True link velocity (for scoring), joint 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[4]" valueReference="236" description="True link velocity (for scoring), joint 4" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[5]" valueReference="237" description="True link velocity (for scoring), joint 5" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[6]" valueReference="238" description="True link velocity (for scoring), joint 6" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[7]" valueReference="239" description="True link velocity (for scoring), joint 7" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd[1]" valueReference="240" description="True link acceleration (for scoring), joint 1" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd[2]" valueReference="241" description="True link acceleration (for scoring), joint 2" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd[3]" valueReference="242" description="True link acceleration (for scoring), joint 3" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd[4]" valueReference="243" description="True link acceleration (for scoring), joint 4" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd[5]" valueReference="244" description="True link acceleration (for scoring), joint 5" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd[6]" valueReference="245" description="True link acceleration (for scoring), joint 6" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd[7]" valueReference="246" description="True link acceleration (for scoring), joint 7" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="temperature" valueReference="247" description="Sensor temperature (not measured by the estimator; for scoring)" causality="output" variability="continuous">
      <Real unit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.enabled" valueReference="248" description="Gyroscopes on (one per link, Bosch BMI088-class, in the accelerometer's sensor frame); off: the gyro outputs are 0 and nothing else changes" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.noise_density.x" valueReference="249" description="Gyro rate noise density of the x axis in (rad/s)/√Hz (0.014 °/s/√Hz = 2.44e-4)" causality="parameter" variability="fixed">
      <Real start="0.0002443460952792061"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.noise_density.y" valueReference="250" description="Gyro rate noise density of the y axis in (rad/s)/√Hz (0.014 °/s/√Hz = 2.44e-4)" causality="parameter" variability="fixed">
      <Real start="0.0002443460952792061"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.noise_density.z" valueReference="251" description="Gyro rate noise density of the z axis in (rad/s)/√Hz (0.014 °/s/√Hz = 2.44e-4)" causality="parameter" variability="fixed">
      <Real start="0.0002443460952792061"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.bias_max" valueReference="252" description="Bound of the gyro's constant 25 °C zero-rate offset, values per axis drawn uniformly from the seed (1 °/s = 0.01745 rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.017453292519943295"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.bias_random_walk" valueReference="253" description="Rate random walk of the gyro bias in (rad/s)/√s (the bias instability; 1.68e-6 from 2 °/h)" causality="parameter" variability="fixed">
      <Real start="1.6794438557724239e-6"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.offset_drift" valueReference="254" description="Gyro zero-rate offset drift magnitude in rad/s per °C (0.015 °/s/K = 2.62e-4), signs per axis drawn from the seed" causality="parameter" variability="fixed">
      <Real start="0.0002617993877991494"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.cutoff" valueReference="255" description="Second-order low-pass cut-off of the gyro" causality="parameter" variability="fixed">
      <Real unit="Hz" start="230.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.range" valueReference="256" description="Gyro measurement range ± (2000 °/s = 34.9 rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="34.90658503988659"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.noise" valueReference="257" description="Gyro white noise on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.filter" valueReference="258" description="Gyro low-pass on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.bias" valueReference="259" description="Gyro constant zero-rate offset on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.random_walk" valueReference="260" description="Gyro bias random walk (bias instability) on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.temperature_effects" valueReference="261" description="Gyro zero-rate offset temperature drift on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="gyro.saturation" valueReference="262" description="Gyro saturation to the range on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="fault[1].sensor" valueReference="263" description="The sensor of link 1 its fault slot hits: acc | gyro" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultSensor" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[2].sensor" valueReference="264" description="The sensor of link 2 its fault slot hits: acc | gyro" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultSensor" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[3].sensor" valueReference="265" description="The sensor of link 3 its fault slot hits: acc | gyro" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultSensor" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[4].sensor" valueReference="266" description="The sensor of link 4 its fault slot hits: acc | gyro" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultSensor" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[5].sensor" valueReference="267" description="The sensor of link 5 its fault slot hits: acc | gyro" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultSensor" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[6].sensor" valueReference="268" description="The sensor of link 6 its fault slot hits: acc | gyro" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultSensor" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[7].sensor" valueReference="269" description="The sensor of link 7 its fault slot hits: acc | gyro" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultSensor" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[1].kind" valueReference="270" description="Fault of link 1's sensor: none | stuck | bias_step | dropout | noise_burst" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[2].kind" valueReference="271" description="Fault of link 2's sensor: none | stuck | bias_step | dropout | noise_burst" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[3].kind" valueReference="272" description="Fault of link 3's sensor: none | stuck | bias_step | dropout | noise_burst" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[4].kind" valueReference="273" description="Fault of link 4's sensor: none | stuck | bias_step | dropout | noise_burst" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[5].kind" valueReference="274" description="Fault of link 5's sensor: none | stuck | bias_step | dropout | noise_burst" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[6].kind" valueReference="275" description="Fault of link 6's sensor: none | stuck | bias_step | dropout | noise_burst" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[7].kind" valueReference="276" description="Fault of link 7's sensor: none | stuck | bias_step | dropout | noise_burst" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKind" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fault[1].time" valueReference="277" description="Onset of link 1's fault, simulation time (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[2].time" valueReference="278" description="Onset of link 2's fault, simulation time (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[3].time" valueReference="279" description="Onset of link 3's fault, simulation time (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[4].time" valueReference="280" description="Onset of link 4's fault, simulation time (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[5].time" valueReference="281" description="Onset of link 5's fault, simulation time (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[6].time" valueReference="282" description="Onset of link 6's fault, simulation time (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[7].time" valueReference="283" description="Onset of link 7's fault, simulation time (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[1].size" valueReference="284" description="Size of link 1's fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[2].size" valueReference="285" description="Size of link 2's fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[3].size" valueReference="286" description="Size of link 3's fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[4].size" valueReference="287" description="Size of link 4's fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[5].size" valueReference="288" description="Size of link 5's fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[6].size" valueReference="289" description="Size of link 6's fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[7].size" valueReference="290" description="Size of link 7's fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[1].duration" valueReference="291" description="Length of link 1's noise burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[2].duration" valueReference="292" description="Length of link 2's noise burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[3].duration" valueReference="293" description="Length of link 3's noise burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[4].duration" valueReference="294" description="Length of link 4's noise burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[5].duration" valueReference="295" description="Length of link 5's noise burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[6].duration" valueReference="296" description="Length of link 6's noise burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault[7].duration" valueReference="297" description="Length of link 7's noise burst (&gt;= 0)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[1].x" valueReference="298" description="Gyroscope on link 1, x axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[2].x" valueReference="299" description="Gyroscope on link 2, x axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[3].x" valueReference="300" description="Gyroscope on link 3, x axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[4].x" valueReference="301" description="Gyroscope on link 4, x axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[5].x" valueReference="302" description="Gyroscope on link 5, x axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[6].x" valueReference="303" description="Gyroscope on link 6, x axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[7].x" valueReference="304" description="Gyroscope on link 7, x axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[1].y" valueReference="305" description="Gyroscope on link 1, y axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[2].y" valueReference="306" description="Gyroscope on link 2, y axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[3].y" valueReference="307" description="Gyroscope on link 3, y axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[4].y" valueReference="308" description="Gyroscope on link 4, y axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[5].y" valueReference="309" description="Gyroscope on link 5, y axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[6].y" valueReference="310" description="Gyroscope on link 6, y axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[7].y" valueReference="311" description="Gyroscope on link 7, y axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[1].z" valueReference="312" description="Gyroscope on link 1, z axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[2].z" valueReference="313" description="Gyroscope on link 2, z axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[3].z" valueReference="314" description="Gyroscope on link 3, z axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[4].z" valueReference="315" description="Gyroscope on link 4, z axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[5].z" valueReference="316" description="Gyroscope on link 5, z axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[6].z" valueReference="317" description="Gyroscope on link 6, z axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="gyro[7].z" valueReference="318" description="Gyroscope on link 7, z axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="185" dependencies="" dependenciesKind=""/>
      <Unknown index="186" dependencies="" dependenciesKind=""/>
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
      <Unknown index="299" dependencies="" dependenciesKind=""/>
      <Unknown index="300" dependencies="" dependenciesKind=""/>
      <Unknown index="301" dependencies="" dependenciesKind=""/>
      <Unknown index="302" dependencies="" dependenciesKind=""/>
      <Unknown index="303" dependencies="" dependenciesKind=""/>
      <Unknown index="304" dependencies="" dependenciesKind=""/>
      <Unknown index="305" dependencies="" dependenciesKind=""/>
      <Unknown index="306" dependencies="" dependenciesKind=""/>
      <Unknown index="307" dependencies="" dependenciesKind=""/>
      <Unknown index="308" dependencies="" dependenciesKind=""/>
      <Unknown index="309" dependencies="" dependenciesKind=""/>
      <Unknown index="310" dependencies="" dependenciesKind=""/>
      <Unknown index="311" dependencies="" dependenciesKind=""/>
      <Unknown index="312" dependencies="" dependenciesKind=""/>
      <Unknown index="313" dependencies="" dependenciesKind=""/>
      <Unknown index="314" dependencies="" dependenciesKind=""/>
      <Unknown index="315" dependencies="" dependenciesKind=""/>
      <Unknown index="316" dependencies="" dependenciesKind=""/>
      <Unknown index="317" dependencies="" dependenciesKind=""/>
      <Unknown index="318" dependencies="" dependenciesKind=""/>
      <Unknown index="319" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="299"/>
      <Unknown index="300"/>
      <Unknown index="301"/>
      <Unknown index="302"/>
      <Unknown index="303"/>
      <Unknown index="304"/>
      <Unknown index="305"/>
      <Unknown index="306"/>
      <Unknown index="307"/>
      <Unknown index="308"/>
      <Unknown index="309"/>
      <Unknown index="310"/>
      <Unknown index="311"/>
      <Unknown index="312"/>
      <Unknown index="313"/>
      <Unknown index="314"/>
      <Unknown index="315"/>
      <Unknown index="316"/>
      <Unknown index="317"/>
      <Unknown index="318"/>
      <Unknown index="319"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="JointTrajectory" guid="{ec8074fa-5a62-0ea3-71f8-fdd16b5b51b0}" description="Reference motions for a 7-joint arm: multi-sine excitation, minimum-jerk moves, and the one-joint-at-a-time accelerometer calibration sequence" version="0.1.0" generationTool="qddot fmi2 export layer" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="JointTrajectory" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="TrajectoryMode" description="The reference motion">
      <Enumeration>
        <Item name="multisine" value="1" description="multi-sine excitation of every joint about home"/>
        <Item name="min_jerk" value="2" description="minimum-jerk moves through the robot's waypoints"/>
        <Item name="calibration" value="3" description="the one-joint-at-a-time accelerometer calibration sequence"/>
        <Item name="hold" value="4" description="stay at home"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="TrajectoryRobot" description="The robot whose joint limits bound the motion">
      <Enumeration>
        <Item name="table_one" value="1" description="the paper's Table I arm's joint limits"/>
        <Item name="panda" value="2" description="the Franka Emika Panda's joint limits"/>
        <Item name="custom" value="3" description="the joint limits of this FMU's own robot (the one it was packed for)"/>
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
    <ScalarVariable name="mode" valueReference="0" description="Motion: multisine | min_jerk | calibration | hold" causality="parameter" variability="fixed">
      <Enumeration declaredType="TrajectoryMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="robot" valueReference="1" description="Robot whose joint limits bound the motion: table_one | panda | custom (this FMU's own robot, table_one)" causality="parameter" variability="fixed">
      <Enumeration declaredType="TrajectoryRobot" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="2" description="Seed of the multi-sine frequencies, phases and amplitudes" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="config_json" valueReference="3" description="Complete trajectory configuration as JSON; replaces every other parameter when not empty" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="home[1]" valueReference="4" description="Rest posture of joint 1 (centre of the excitation)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="home[2]" valueReference="5" description="Rest posture of joint 2 (centre of the excitation)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="home[3]" valueReference="6" description="Rest posture of joint 3 (centre of the excitation)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="home[4]" valueReference="7" description="Rest posture of joint 4 (centre of the excitation)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.3"/>
    </ScalarVariable>
    <ScalarVariable name="home[5]" valueReference="8" description="Rest posture of joint 5 (centre of the excitation)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="home[6]" valueReference="9" description="Rest posture of joint 6 (centre of the excitation)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="home[7]" valueReference="10" description="Rest posture of joint 7 (centre of the excitation)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="multisine.f_min" valueReference="11" description="Lower edge of the multi-sine frequency band" causality="parameter" variability="fixed">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="multisine.f_max" valueReference="12" description="Upper edge of the multi-sine frequency band" causality="parameter" variability="fixed">
      <Real unit="Hz" start="6.0"/>
    </ScalarVariable>
    <ScalarVariable name="multisine.sines_per_joint" valueReference="13" description="Sine components per joint (1..16)" causality="parameter" variability="fixed">
      <Integer start="4"/>
    </ScalarVariable>
    <ScalarVariable name="multisine.margin" valueReference="14" description="Fraction of each joint limit the multi-sine may reach, in (0, 1]" causality="parameter" variability="fixed">
      <Real unit="1" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="multisine.ramp_duration" valueReference="15" description="Duration of the smooth ramp-in of the multi-sine" causality="parameter" variability="fixed">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.amplitude[1]" valueReference="16" description="Calibration sine amplitude of joint 1" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.amplitude[2]" valueReference="17" description="Calibration sine amplitude of joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.amplitude[3]" valueReference="18" description="Calibration sine amplitude of joint 3" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.amplitude[4]" valueReference="19" description="Calibration sine amplitude of joint 4" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.amplitude[5]" valueReference="20" description="Calibration sine amplitude of joint 5" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.amplitude[6]" valueReference="21" description="Calibration sine amplitude of joint 6" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.amplitude[7]" valueReference="22" description="Calibration sine amplitude of joint 7" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.move_duration" valueReference="23" description="Duration of each quarter-period move of the calibration sine" causality="parameter" variability="fixed">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.still_duration" valueReference="24" description="Duration of each still phase (stagnation) of the calibration sequence" causality="parameter" variability="fixed">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.cycles" valueReference="25" description="Full sine periods per joint in the calibration sequence" causality="parameter" variability="fixed">
      <Integer start="2"/>
    </ScalarVariable>
    <ScalarVariable name="duration" valueReference="26" description="Time after which the reference stays constant (end of the sequence); 0 for the unbounded multi-sine" causality="calculatedParameter" variability="fixed">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[1]" valueReference="27" description="Desired link position of joint 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[2]" valueReference="28" description="Desired link position of joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[3]" valueReference="29" description="Desired link position of joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[4]" valueReference="30" description="Desired link position of joint 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[5]" valueReference="31" description="Desired link position of joint 5" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[6]" valueReference="32" description="Desired link position of joint 6" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_d[7]" valueReference="33" description="Desired link position of joint 7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[1]" valueReference="34" description="Desired link velocity of joint 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[2]" valueReference="35" description="Desired link velocity of joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[3]" valueReference="36" description="Desired link velocity of joint 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[4]" valueReference="37" description="Desired link velocity of joint 4" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[5]" valueReference="38" description="Desired link velocity of joint 5" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[6]" valueReference="39" description="Desired link velocity of joint 6" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd_d[7]" valueReference="40" description="Desired link velocity of joint 7" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[1]" valueReference="41" description="Desired link acceleration of joint 1" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[2]" valueReference="42" description="Desired link acceleration of joint 2" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[3]" valueReference="43" description="Desired link acceleration of joint 3" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[4]" valueReference="44" description="Desired link acceleration of joint 4" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[5]" valueReference="45" description="Desired link acceleration of joint 5" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[6]" valueReference="46" description="Desired link acceleration of joint 6" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="qdd_d[7]" valueReference="47" description="Desired link acceleration of joint 7" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="excited_joint" valueReference="48" description="Calibration mode: the joint being excited (1..7), 0 when none" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="28" dependencies="" dependenciesKind=""/>
      <Unknown index="29" dependencies="" dependenciesKind=""/>
      <Unknown index="30" dependencies="" dependenciesKind=""/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
      <Unknown index="32" dependencies="" dependenciesKind=""/>
      <Unknown index="33" dependencies="" dependenciesKind=""/>
      <Unknown index="34" dependencies="" dependenciesKind=""/>
      <Unknown index="35" dependencies="" dependenciesKind=""/>
      <Unknown index="36" dependencies="" dependenciesKind=""/>
      <Unknown index="37" dependencies="" dependenciesKind=""/>
      <Unknown index="38" dependencies="" dependenciesKind=""/>
      <Unknown index="39" dependencies="" dependenciesKind=""/>
      <Unknown index="40" dependencies="" dependenciesKind=""/>
      <Unknown index="41" dependencies="" dependenciesKind=""/>
      <Unknown index="42" dependencies="" dependenciesKind=""/>
      <Unknown index="43" dependencies="" dependenciesKind=""/>
      <Unknown index="44" dependencies="" dependenciesKind=""/>
      <Unknown index="45" dependencies="" dependenciesKind=""/>
      <Unknown index="46" dependencies="" dependenciesKind=""/>
      <Unknown index="47" dependencies="" dependenciesKind=""/>
      <Unknown index="48" dependencies="" dependenciesKind=""/>
      <Unknown index="49" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

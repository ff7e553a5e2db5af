<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CableRobotDrives" guid="{312a92c9-04b7-9f19-22bc-717763df9978}" description="Four DC motor drives with PI current loops and voltage and current limits, for the elastic cable robot&apos;s motors" version="0.1.0" generationTool="cablerobot 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="8">
  <ModelExchange modelIdentifier="CableRobotDrives" completedIntegratorStepNotNeeded="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="CableRobotDrives" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="A.s">
      <BaseUnit s="1" A="1"/>
    </Unit>
    <Unit name="A/s">
      <BaseUnit s="-1" A="1"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Instantiation, initialization, termination and other events"/>
    <Category name="logStatusWarning" description="Calls that return Warning or Discard"/>
    <Category name="logStatusError" description="Calls that return Error or Fatal"/>
    <Category name="logAll" description="Everything, including every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.0001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="u_cmd[1]" valueReference="0" description="torque command of motor 1 (the controller&apos;s u[1])" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="u_cmd[2]" valueReference="1" description="torque command of motor 2 (the controller&apos;s u[2])" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="u_cmd[3]" valueReference="2" description="torque command of motor 3 (the controller&apos;s u[3])" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="u_cmd[4]" valueReference="3" description="torque command of motor 4 (the controller&apos;s u[4])" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="qdot[1]" valueReference="4" description="speed of motor 1 (the plant&apos;s qdot[1]), for the back-EMF" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="qdot[2]" valueReference="5" description="speed of motor 2 (the plant&apos;s qdot[2]), for the back-EMF" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="qdot[3]" valueReference="6" description="speed of motor 3 (the plant&apos;s qdot[3]), for the back-EMF" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="qdot[4]" valueReference="7" description="speed of motor 4 (the plant&apos;s qdot[4]), for the back-EMF" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="u[1]" valueReference="8" description="torque k_t i delivered by motor 1" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="u[2]" valueReference="9" description="torque k_t i delivered by motor 2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="u[3]" valueReference="10" description="torque k_t i delivered by motor 3" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="u[4]" valueReference="11" description="torque k_t i delivered by motor 4" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="current[1]" valueReference="12" description="armature current i of motor 1" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="current[2]" valueReference="13" description="armature current i of motor 2" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="current[3]" valueReference="14" description="armature current i of motor 3" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="current[4]" valueReference="15" description="armature current i of motor 4" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="voltage[1]" valueReference="16" description="armature voltage of motor 1: K_p (i* - i) + K_i z within Vmax" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="voltage[2]" valueReference="17" description="armature voltage of motor 2: K_p (i* - i) + K_i z within Vmax" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="voltage[3]" valueReference="18" description="armature voltage of motor 3: K_p (i* - i) + K_i z within Vmax" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="voltage[4]" valueReference="19" description="armature voltage of motor 4: K_p (i* - i) + K_i z within Vmax" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="saturated[1]" valueReference="20" description="drive 1 met its voltage or current limit during the last step (or does now)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="saturated[2]" valueReference="21" description="drive 2 met its voltage or current limit during the last step (or does now)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="saturated[3]" valueReference="22" description="drive 3 met its voltage or current limit during the last step (or does now)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="saturated[4]" valueReference="23" description="drive 4 met its voltage or current limit during the last step (or does now)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="kt" valueReference="24" description="torque constant k_t at the pulley (= back-EMF constant k_e in V.s/rad)" causality="parameter" variability="fixed">
      <Real unit="N.m/A" start="3.02"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="R" valueReference="25" description="armature resistance" causality="parameter" variability="fixed">
      <Real unit="Ohm" start="0.299"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="L" valueReference="26" description="armature inductance" causality="parameter" variability="fixed">
      <Real unit="H" start="8.2e-5"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="bandwidth" valueReference="27" description="current-loop bandwidth omega_c / 2 pi (K_p = L omega_c, K_i = R omega_c)" causality="parameter" variability="fixed">
      <Real unit="Hz" start="1000"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="Vmax" valueReference="28" description="voltage limit of the power stage (a huge value for none)" causality="parameter" variability="fixed">
      <Real unit="V" start="24"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="Imax" valueReference="29" description="limit of the current command i* (a huge value for none)" causality="parameter" variability="fixed">
      <Real unit="A" start="5"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="steady_start" valueReference="30" description="true: start holding the torque command and speed set during initialization (in steady state); false: start at zero current" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="solver_step" valueReference="31" description="largest sub-step at which entering the voltage limit is checked (the loop is exact between)" causality="parameter" variability="fixed">
      <Real unit="s" start="1e-6"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="z[1]" valueReference="32" description="integral of the current error i* - i of drive 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="A.s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="z[2]" valueReference="33" description="integral of the current error i* - i of drive 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="A.s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="z[3]" valueReference="34" description="integral of the current error i* - i of drive 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="A.s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="z[4]" valueReference="35" description="integral of the current error i* - i of drive 4" causality="local" variability="continuous" initial="calculated">
      <Real unit="A.s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="der(current[1])" valueReference="36" description="di/dt of drive 1: (V - R i - k_e qdot) / L" causality="local" variability="continuous" initial="calculated">
      <Real derivative="13" unit="A/s"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="der(current[2])" valueReference="37" description="di/dt of drive 2: (V - R i - k_e qdot) / L" causality="local" variability="continuous" initial="calculated">
      <Real derivative="14" unit="A/s"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="der(current[3])" valueReference="38" description="di/dt of drive 3: (V - R i - k_e qdot) / L" causality="local" variability="continuous" initial="calculated">
      <Real derivative="15" unit="A/s"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="der(current[4])" valueReference="39" description="di/dt of drive 4: (V - R i - k_e qdot) / L" causality="local" variability="continuous" initial="calculated">
      <Real derivative="16" unit="A/s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="der(z[1])" valueReference="40" description="dz/dt of drive 1: i* - i, 0 at the voltage limit" causality="local" variability="continuous" initial="calculated">
      <Real derivative="33" unit="A"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="der(z[2])" valueReference="41" description="dz/dt of drive 2: i* - i, 0 at the voltage limit" causality="local" variability="continuous" initial="calculated">
      <Real derivative="34" unit="A"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="der(z[3])" valueReference="42" description="dz/dt of drive 3: i* - i, 0 at the voltage limit" causality="local" variability="continuous" initial="calculated">
      <Real derivative="35" unit="A"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="der(z[4])" valueReference="43" description="dz/dt of drive 4: i* - i, 0 at the voltage limit" causality="local" variability="continuous" initial="calculated">
      <Real derivative="36" unit="A"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies="13"/>
      <Unknown index="10" dependencies="14"/>
      <Unknown index="11" dependencies="15"/>
      <Unknown index="12" dependencies="16"/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies="1 13 33"/>
      <Unknown index="18" dependencies="2 14 34"/>
      <Unknown index="19" dependencies="3 15 35"/>
      <Unknown index="20" dependencies="4 16 36"/>
      <Unknown index="21" dependencies="1 13 33"/>
      <Unknown index="22" dependencies="2 14 34"/>
      <Unknown index="23" dependencies="3 15 35"/>
      <Unknown index="24" dependencies="4 16 36"/>
    </Outputs>
    <Derivatives>
      <Unknown index="37" dependencies="1 5 13 33"/>
      <Unknown index="38" dependencies="2 6 14 34"/>
      <Unknown index="39" dependencies="3 7 15 35"/>
      <Unknown index="40" dependencies="4 8 16 36"/>
      <Unknown index="41" dependencies="1 13 33"/>
      <Unknown index="42" dependencies="2 14 34"/>
      <Unknown index="43" dependencies="3 15 35"/>
      <Unknown index="44" dependencies="4 16 36"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="9" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 25 26 27 28 29 30 31 32"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

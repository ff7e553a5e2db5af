<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CableRobotDrives" instantiationToken="{115b58df-677d-2f88-91fe-d7522bf8695a}" description="Four DC motor drives with PI current loops and voltage and current limits, for the elastic cable robot&apos;s motors" version="0.1.0" generationTool="cablerobot 0.1.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="CableRobotDrives" needsCompletedIntegratorStep="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"/>
  <CoSimulation modelIdentifier="CableRobotDrives" canHandleVariableCommunicationStepSize="true" hasEventMode="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"/>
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
    <Float64 name="time" valueReference="44" description="simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u_cmd" valueReference="0" description="torque commands of the motors (the controller&apos;s u)" causality="input" variability="continuous" unit="N.m" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="qdot" valueReference="4" description="motor speeds (the plant&apos;s qdot), for the back-EMF" causality="input" variability="continuous" unit="rad/s" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="u" valueReference="8" description="torques k_t i delivered by the motors" causality="output" variability="continuous" unit="N.m">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="current" valueReference="12" description="armature currents i of the motors" causality="output" variability="continuous" unit="A">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="voltage" valueReference="16" description="armature voltages: K_p (i* - i) + K_i z within Vmax" causality="output" variability="continuous" unit="V">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="saturated" valueReference="20" description="each drive met its voltage or current limit during the last step (or does now)" causality="output" variability="discrete">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="kt" valueReference="24" description="torque constant k_t at the pulley (= back-EMF constant k_e in V.s/rad)" causality="parameter" variability="fixed" unit="N.m/A" start="3.02"/>
    <Float64 name="R" valueReference="25" description="armature resistance" causality="parameter" variability="fixed" unit="Ohm" start="0.299"/>
    <Float64 name="L" valueReference="26" description="armature inductance" causality="parameter" variability="fixed" unit="H" start="8.2e-5"/>
    <Float64 name="bandwidth" valueReference="27" description="current-loop bandwidth omega_c / 2 pi (K_p = L omega_c, K_i = R omega_c)" causality="parameter" variability="fixed" unit="Hz" start="1000"/>
    <Float64 name="Vmax" valueReference="28" description="voltage limit of the power stage (a huge value for none)" causality="parameter" variability="fixed" unit="V" start="24"/>
    <Float64 name="Imax" valueReference="29" description="limit of the current command i* (a huge value for none)" causality="parameter" variability="fixed" unit="A" start="5"/>
    <Boolean name="steady_start" valueReference="30" description="true: start holding the torque command and speed set during initialization (in steady state); false: start at zero current" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="solver_step" valueReference="31" description="largest sub-step at which entering the voltage limit is checked (the loop is exact between)" causality="parameter" variability="fixed" unit="s" start="1e-6"/>
    <Float64 name="z" valueReference="32" description="integrals of the current errors i* - i of the drives (A.s)" causality="local" variability="continuous" initial="calculated" unit="A.s">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="der(current)" valueReference="36" description="dcurrent/dt" causality="local" variability="continuous" initial="calculated" unit="A/s" derivative="12">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="der(z)" valueReference="40" description="dz/dt" causality="local" variability="continuous" initial="calculated" unit="A" derivative="32">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="eventIndicators" valueReference="45" description="the event indicators: an event happens where one changes sign" causality="local" variability="continuous" initial="calculated">
      <Dimension start="8"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies="12"/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="16" dependencies="0 12 32"/>
    <Output valueReference="20" dependencies="0 12 32"/>
    <ContinuousStateDerivative valueReference="36" dependencies="0 4 12 32"/>
    <ContinuousStateDerivative valueReference="40" dependencies="0 12 32"/>
    <InitialUnknown valueReference="8" dependencies="0 4 24 25 26 27 28 29 30 31"/>
    <InitialUnknown valueReference="12" dependencies="0 4 24 25 26 27 28 29 30 31"/>
    <InitialUnknown valueReference="16" dependencies="0 4 24 25 26 27 28 29 30 31"/>
    <InitialUnknown valueReference="20" dependencies="0 4 24 25 26 27 28 29 30 31"/>
    <InitialUnknown valueReference="32" dependencies="0 4 24 25 26 27 28 29 30 31"/>
    <InitialUnknown valueReference="36" dependencies="0 4 24 25 26 27 28 29 30 31"/>
    <InitialUnknown valueReference="40" dependencies="0 4 24 25 26 27 28 29 30 31"/>
    <EventIndicator valueReference="45"/>
  </ModelStructure>
</fmiModelDescription>

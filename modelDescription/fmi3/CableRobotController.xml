<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CableRobotController" instantiationToken="{2ee3f1ac-9214-0402-71e3-655a538e49d6}" description="Robust PID with internal force plus corrective term for an elastic cable robot (Khosravi &amp; Taghirad, eqs. 3, 4, 12)" version="0.1.0" generationTool="cablerobot 0.1.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="CableRobotController" needsCompletedIntegratorStep="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"/>
  <CoSimulation modelIdentifier="CableRobotController" canHandleVariableCommunicationStepSize="true" hasEventMode="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m.s">
      <BaseUnit m="1" s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad.s">
      <BaseUnit s="1" rad="1"/>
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
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="68" description="simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="x" valueReference="0" description="measured platform x" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="y" valueReference="1" description="measured platform y" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="phi" valueReference="2" description="measured platform phi" causality="input" variability="continuous" unit="rad" start="0"/>
    <Float64 name="vx" valueReference="3" description="measured dx/dt" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="vy" valueReference="4" description="measured dy/dt" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="omega" valueReference="5" description="measured dphi/dt" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="L1dot" valueReference="6" description="measured dL1/dt (cable side)" causality="input" variability="continuous" unit="m/s" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="L2dot" valueReference="10" description="measured dL2/dt = r qdot (motor side)" causality="input" variability="continuous" unit="m/s" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="xd" valueReference="14" description="external reference x_d (used when reference = 2)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="yd" valueReference="15" description="external reference y_d (used when reference = 2)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="phid" valueReference="16" description="external reference phi_d (used when reference = 2)" causality="input" variability="continuous" unit="rad" start="0"/>
    <Float64 name="vxd" valueReference="17" description="external reference dx_d/dt (used when reference = 2)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="vyd" valueReference="18" description="external reference dy_d/dt (used when reference = 2)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="omegad" valueReference="19" description="external reference dphi_d/dt (used when reference = 2)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="u" valueReference="20" description="motor torques u = u_r + Kd (L1dot - L2dot)" causality="output" variability="continuous" unit="N.m">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="e_x" valueReference="24" description="tracking error x_d - x" causality="output" variability="continuous" unit="m"/>
    <Float64 name="e_y" valueReference="25" description="tracking error y_d - y" causality="output" variability="continuous" unit="m"/>
    <Float64 name="e_phi" valueReference="26" description="tracking error phi_d - phi" causality="output" variability="continuous" unit="rad"/>
    <Float64 name="x_ref" valueReference="27" description="the reference x_d in use" causality="output" variability="continuous" unit="m"/>
    <Float64 name="y_ref" valueReference="28" description="the reference y_d in use" causality="output" variability="continuous" unit="m"/>
    <Float64 name="phi_ref" valueReference="29" description="the reference phi_d in use" causality="output" variability="continuous" unit="rad"/>
    <Float64 name="tension_cmd" valueReference="30" description="tensions the rigid law commands: t_r + lambda n" causality="output" variability="continuous" unit="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="lambda" valueReference="34" description="internal force lambda along the null vector n of J^T (Q = -lambda n)" causality="output" variability="continuous" unit="N"/>
    <Boolean name="tensions_feasible" valueReference="35" description="false when no lambda keeps every commanded tension within [tmin, tmax]" causality="output" variability="discrete"/>
    <Float64 name="KP" valueReference="36" description="proportional gain (K_P = KP I)" causality="parameter" variability="tunable" start="250"/>
    <Float64 name="KV" valueReference="37" description="derivative gain (K_V = KV I)" causality="parameter" variability="tunable" start="40"/>
    <Float64 name="KI" valueReference="38" description="integral gain (K_I = KI I)" causality="parameter" variability="tunable" start="20"/>
    <Float64 name="Kd" valueReference="39" description="corrective-term gain (K_d = Kd I)" causality="parameter" variability="tunable" start="350"/>
    <Float64 name="tmin" valueReference="40" description="smallest tension the internal force keeps in every cable" causality="parameter" variability="tunable" unit="N" start="1"/>
    <Float64 name="tmax" valueReference="41" description="largest commanded tension (the cables&apos; and motors&apos; rating; centre keeps cables near (tmin + tmax) / 2)" causality="parameter" variability="tunable" unit="N" start="100"/>
    <Boolean name="corrective" valueReference="42" description="add the corrective term Kd (L1dot - L2dot) of eq. 12 (false: the rigid law u_r alone)" causality="parameter" variability="tunable" start="true"/>
    <Float64 name="r" valueReference="43" description="pulley radius" causality="parameter" variability="fixed" unit="m" start="0.035"/>
    <Float64 name="anchor[1].x" valueReference="44" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.12"/>
    <Float64 name="anchor[1].y" valueReference="45" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.05"/>
    <Float64 name="anchor[2].x" valueReference="46" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.12"/>
    <Float64 name="anchor[2].y" valueReference="47" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.05"/>
    <Float64 name="anchor[3].x" valueReference="48" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.12"/>
    <Float64 name="anchor[3].y" valueReference="49" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.05"/>
    <Float64 name="anchor[4].x" valueReference="50" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.12"/>
    <Float64 name="anchor[4].y" valueReference="51" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.05"/>
    <Float64 name="attachment[1].x" valueReference="52" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed" unit="m" start="-0.25"/>
    <Float64 name="attachment[1].y" valueReference="53" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="attachment[2].x" valueReference="54" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed" unit="m" start="-0.25"/>
    <Float64 name="attachment[2].y" valueReference="55" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="attachment[3].x" valueReference="56" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0.25"/>
    <Float64 name="attachment[3].y" valueReference="57" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="attachment[4].x" valueReference="58" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0.25"/>
    <Float64 name="attachment[4].y" valueReference="59" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Int32 name="reference" valueReference="60" description="1: the paper&apos;s trajectory; 2: the external inputs xd, yd, phid, vxd, vyd, omegad" causality="parameter" variability="fixed" min="1" max="2" start="1"/>
    <String name="distribution" valueReference="61" description="how lambda is chosen: &quot;min-lift&quot; (only when a cable would go below tmin) or &quot;centre&quot; (middle of the feasible interval)" causality="parameter" variability="fixed">
      <Start value="min-lift"/>
    </String>
    <Float64 name="I_x" valueReference="62" description="integral of e_x" causality="local" variability="continuous" initial="calculated" unit="m.s"/>
    <Float64 name="I_y" valueReference="63" description="integral of e_y" causality="local" variability="continuous" initial="calculated" unit="m.s"/>
    <Float64 name="I_phi" valueReference="64" description="integral of e_phi" causality="local" variability="continuous" initial="calculated" unit="rad.s"/>
    <Float64 name="der(I_x)" valueReference="65" description="dI_x/dt = e_x" causality="local" variability="continuous" initial="calculated" unit="m" derivative="62"/>
    <Float64 name="der(I_y)" valueReference="66" description="dI_y/dt = e_y" causality="local" variability="continuous" initial="calculated" unit="m" derivative="63"/>
    <Float64 name="der(I_phi)" valueReference="67" description="dI_phi/dt = e_phi" causality="local" variability="continuous" initial="calculated" unit="rad" derivative="64"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="20" dependencies="0 1 2 3 4 5 6 10 14 15 16 17 18 19 62 63 64"/>
    <Output valueReference="24" dependencies="0 14"/>
    <Output valueReference="25" dependencies="1 15"/>
    <Output valueReference="26" dependencies="2 16"/>
    <Output valueReference="27" dependencies="14"/>
    <Output valueReference="28" dependencies="15"/>
    <Output valueReference="29" dependencies="16"/>
    <Output valueReference="30" dependencies="0 1 2 3 4 5 14 15 16 17 18 19 62 63 64"/>
    <Output valueReference="34" dependencies="0 1 2 3 4 5 14 15 16 17 18 19 62 63 64"/>
    <Output valueReference="35" dependencies="0 1 2 3 4 5 14 15 16 17 18 19 62 63 64"/>
    <ContinuousStateDerivative valueReference="65" dependencies="0 14"/>
    <ContinuousStateDerivative valueReference="66" dependencies="1 15"/>
    <ContinuousStateDerivative valueReference="67" dependencies="2 16"/>
    <InitialUnknown valueReference="20" dependencies="0 1 2 3 4 5 6 10 14 15 16 17 18 19 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="24" dependencies="0 14 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="25" dependencies="1 15 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="26" dependencies="2 16 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="27" dependencies="14 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="28" dependencies="15 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="29" dependencies="16 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="30" dependencies="0 1 2 3 4 5 14 15 16 17 18 19 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="34" dependencies="0 1 2 3 4 5 14 15 16 17 18 19 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="35" dependencies="0 1 2 3 4 5 14 15 16 17 18 19 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="62" dependencies="36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="63" dependencies="36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="64" dependencies="36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="65" dependencies="0 14 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="66" dependencies="1 15 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
    <InitialUnknown valueReference="67" dependencies="2 16 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61"/>
  </ModelStructure>
</fmiModelDescription>

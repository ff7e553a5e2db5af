<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CableRobotController" guid="{1df4da13-473e-ebb2-88a7-68e1cc07cf95}" description="Robust PID with internal force plus corrective term for an elastic cable robot (Khosravi &amp; Taghirad, eqs. 3, 4, 12)" version="0.1.0" generationTool="cablerobot 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="CableRobotController" completedIntegratorStepNotNeeded="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="CableRobotController" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Instantiation, initialization, termination and other events"/>
    <Category name="logStatusWarning" description="Calls that return Warning or Discard"/>
    <Category name="logStatusError" description="Calls that return Error or Fatal"/>
    <Category name="logAll" description="Everything, including every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="x" valueReference="0" description="measured platform x" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y" valueReference="1" description="measured platform y" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="phi" valueReference="2" description="measured platform phi" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="vx" valueReference="3" description="measured dx/dt" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="vy" valueReference="4" description="measured dy/dt" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="omega" valueReference="5" description="measured dphi/dt" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="L1dot[1]" valueReference="6" description="measured dL1_1/dt (cable side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="L1dot[2]" valueReference="7" description="measured dL1_2/dt (cable side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="L1dot[3]" valueReference="8" description="measured dL1_3/dt (cable side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="L1dot[4]" valueReference="9" description="measured dL1_4/dt (cable side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="L2dot[1]" valueReference="10" description="measured dL2_1/dt = r qdot (motor side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="L2dot[2]" valueReference="11" description="measured dL2_2/dt = r qdot (motor side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="L2dot[3]" valueReference="12" description="measured dL2_3/dt = r qdot (motor side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="L2dot[4]" valueReference="13" description="measured dL2_4/dt = r qdot (motor side)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="xd" valueReference="14" description="external reference x_d (used when reference = 2)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="yd" valueReference="15" description="external reference y_d (used when reference = 2)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="phid" valueReference="16" description="external reference phi_d (used when reference = 2)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="vxd" valueReference="17" description="external reference dx_d/dt (used when reference = 2)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="vyd" valueReference="18" description="external reference dy_d/dt (used when reference = 2)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="omegad" valueReference="19" description="external reference dphi_d/dt (used when reference = 2)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="u[1]" valueReference="20" description="motor torque u_1 = u_r + Kd (L1dot - L2dot)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="u[2]" valueReference="21" description="motor torque u_2 = u_r + Kd (L1dot - L2dot)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="u[3]" valueReference="22" description="motor torque u_3 = u_r + Kd (L1dot - L2dot)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="u[4]" valueReference="23" description="motor torque u_4 = u_r + Kd (L1dot - L2dot)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="e_x" valueReference="24" description="tracking error x_d - x" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="e_y" valueReference="25" description="tracking error y_d - y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="e_phi" valueReference="26" description="tracking error phi_d - phi" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="x_ref" valueReference="27" description="the reference x_d in use" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="y_ref" valueReference="28" description="the reference y_d in use" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="phi_ref" valueReference="29" description="the reference phi_d in use" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="tension_cmd[1]" valueReference="30" description="tension the rigid law commands in cable 1: t_r + lambda n" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="tension_cmd[2]" valueReference="31" description="tension the rigid law commands in cable 2: t_r + lambda n" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="tension_cmd[3]" valueReference="32" description="tension the rigid law commands in cable 3: t_r + lambda n" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="tension_cmd[4]" valueReference="33" description="tension the rigid law commands in cable 4: t_r + lambda n" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="lambda" valueReference="34" description="internal force lambda along the null vector n of J^T (Q = -lambda n)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="tensions_feasible" valueReference="35" description="false when no lambda keeps every commanded tension within [tmin, tmax]" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="KP" valueReference="36" description="proportional gain (K_P = KP I)" causality="parameter" variability="tunable">
      <Real start="250"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="KV" valueReference="37" description="derivative gain (K_V = KV I)" causality="parameter" variability="tunable">
      <Real start="40"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="KI" valueReference="38" description="integral gain (K_I = KI I)" causality="parameter" variability="tunable">
      <Real start="20"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="Kd" valueReference="39" description="corrective-term gain (K_d = Kd I)" causality="parameter" variability="tunable">
      <Real start="350"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="tmin" valueReference="40" description="smallest tension the internal force keeps in every cable" causality="parameter" variability="tunable">
      <Real unit="N" start="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="tmax" valueReference="41" description="largest commanded tension (the cables&apos; and motors&apos; rating; centre keeps cables near (tmin + tmax) / 2)" causality="parameter" variability="tunable">
      <Real unit="N" start="100"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="corrective" valueReference="42" description="add the corrective term Kd (L1dot - L2dot) of eq. 12 (false: the rigid law u_r alone)" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="r" valueReference="43" description="pulley radius" causality="parameter" variability="fixed">
      <Real unit="m" start="0.035"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="anchor[1].x" valueReference="44" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.12"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="anchor[1].y" valueReference="45" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.05"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="anchor[2].x" valueReference="46" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.12"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="anchor[2].y" valueReference="47" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.05"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="anchor[3].x" valueReference="48" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.12"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="anchor[3].y" valueReference="49" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.05"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="anchor[4].x" valueReference="50" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.12"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="anchor[4].y" valueReference="51" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.05"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="attachment[1].x" valueReference="52" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.25"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="attachment[1].y" valueReference="53" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="attachment[2].x" valueReference="54" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.25"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="attachment[2].y" valueReference="55" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="attachment[3].x" valueReference="56" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="attachment[3].y" valueReference="57" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="attachment[4].x" valueReference="58" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="attachment[4].y" valueReference="59" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="reference" valueReference="60" description="1: the paper&apos;s trajectory; 2: the external inputs xd, yd, phid, vxd, vyd, omegad" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="distribution" valueReference="61" description="how lambda is chosen: &quot;min-lift&quot; (only when a cable would go below tmin) or &quot;centre&quot; (middle of the feasible interval)" causality="parameter" variability="fixed">
      <String start="min-lift"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="I_x" valueReference="62" description="integral of e_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m.s"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="I_y" valueReference="63" description="integral of e_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m.s"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="I_phi" valueReference="64" description="integral of e_phi" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad.s"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="der(I_x)" valueReference="65" description="dI_x/dt = e_x" causality="local" variability="continuous" initial="calculated">
      <Real derivative="63" unit="m"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="der(I_y)" valueReference="66" description="dI_y/dt = e_y" causality="local" variability="continuous" initial="calculated">
      <Real derivative="64" unit="m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="der(I_phi)" valueReference="67" description="dI_phi/dt = e_phi" causality="local" variability="continuous" initial="calculated">
      <Real derivative="65" unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 11 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 8 12 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 9 13 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 10 14 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="25" dependencies="1 15"/>
      <Unknown index="26" dependencies="2 16"/>
      <Unknown index="27" dependencies="3 17"/>
      <Unknown index="28" dependencies="15"/>
      <Unknown index="29" dependencies="16"/>
      <Unknown index="30" dependencies="17"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 63 64 65"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 63 64 65"/>
    </Outputs>
    <Derivatives>
      <Unknown index="66" dependencies="1 15"/>
      <Unknown index="67" dependencies="2 16"/>
      <Unknown index="68" dependencies="3 17"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 11 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 8 12 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 9 13 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 10 14 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="25" dependencies="1 15 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="26" dependencies="2 16 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="27" dependencies="3 17 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="28" dependencies="15 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="29" dependencies="16 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="30" dependencies="17 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 15 16 17 18 19 20 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="63" dependencies="37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="64" dependencies="37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="65" dependencies="37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="66" dependencies="1 15 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="67" dependencies="2 16 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="68" dependencies="3 17 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CableRobotPlant" guid="{1fb80268-a089-681c-10c6-2fccddc4ae94}" description="Planar cable-driven parallel robot with four elastic cables (Khosravi &amp; Taghirad, eqs. 10-11)" version="0.1.0" generationTool="cablerobot 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="4">
  <ModelExchange modelIdentifier="CableRobotPlant" completedIntegratorStepNotNeeded="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="CableRobotPlant" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
    <!-- index 1 -->
    <ScalarVariable name="u[1]" valueReference="0" description="motor torque u_1 (hold cable 1 at tension tau with u = -r tau)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="u[2]" valueReference="1" description="motor torque u_2 (hold cable 2 at tension tau with u = -r tau)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="u[3]" valueReference="2" description="motor torque u_3 (hold cable 3 at tension tau with u = -r tau)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="u[4]" valueReference="3" description="motor torque u_4 (hold cable 4 at tension tau with u = -r tau)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="Td[1]" valueReference="4" description="disturbance T_d on x" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="Td[2]" valueReference="5" description="disturbance T_d on y" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="Td[3]" valueReference="6" description="disturbance T_d on phi" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="x" valueReference="7" description="platform pose x" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="y" valueReference="8" description="platform pose y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="phi" valueReference="9" description="platform pose phi" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="vx" valueReference="10" description="platform rate dx/dt" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="vy" valueReference="11" description="platform rate dy/dt" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="omega" valueReference="12" description="platform rate dphi/dt" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="L1[1]" valueReference="13" description="length of cable 1 between anchor and platform" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="L1[2]" valueReference="14" description="length of cable 2 between anchor and platform" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="L1[3]" valueReference="15" description="length of cable 3 between anchor and platform" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="L1[4]" valueReference="16" description="length of cable 4 between anchor and platform" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="L1dot[1]" valueReference="17" description="dL1_1/dt = J_1 xdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="L1dot[2]" valueReference="18" description="dL1_2/dt = J_2 xdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="L1dot[3]" valueReference="19" description="dL1_3/dt = J_3 xdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="L1dot[4]" valueReference="20" description="dL1_4/dt = J_4 xdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="L2[1]" valueReference="21" description="cable length at motor 1: L0 + r q" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="L2[2]" valueReference="22" description="cable length at motor 2: L0 + r q" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="L2[3]" valueReference="23" description="cable length at motor 3: L0 + r q" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="L2[4]" valueReference="24" description="cable length at motor 4: L0 + r q" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="L2dot[1]" valueReference="25" description="dL2_1/dt = r qdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="L2dot[2]" valueReference="26" description="dL2_2/dt = r qdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="L2dot[3]" valueReference="27" description="dL2_3/dt = r qdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="L2dot[4]" valueReference="28" description="dL2_4/dt = r qdot" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="q[1]" valueReference="29" description="angle of motor 1" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="q[2]" valueReference="30" description="angle of motor 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="q[3]" valueReference="31" description="angle of motor 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="q[4]" valueReference="32" description="angle of motor 4" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="qdot[1]" valueReference="33" description="rate of motor 1" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="qdot[2]" valueReference="34" description="rate of motor 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="qdot[3]" valueReference="35" description="rate of motor 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="qdot[4]" valueReference="36" description="rate of motor 4" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="tension[1]" valueReference="37" description="tension of cable 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="tension[2]" valueReference="38" description="tension of cable 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="tension[3]" valueReference="39" description="tension of cable 3" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="tension[4]" valueReference="40" description="tension of cable 4" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="m" valueReference="41" description="platform mass" causality="parameter" variability="fixed">
      <Real unit="kg" start="2.5"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="Iz" valueReference="42" description="platform inertia about its centre of mass" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.03"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="Im" valueReference="43" description="inertia of each motor" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.6"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="r" valueReference="44" description="pulley radius" causality="parameter" variability="fixed">
      <Real unit="m" start="0.035"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="K" valueReference="45" description="axial stiffness of each cable" causality="parameter" variability="fixed">
      <Real unit="N/m" start="1000"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="D" valueReference="46" description="viscous damping of each motor" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="Fd[1]" valueReference="47" description="viscous friction on x" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="Fd[2]" valueReference="48" description="viscous friction on y" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="Fd[3]" valueReference="49" description="viscous friction on phi" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="Fs[1]" valueReference="50" description="Coulomb friction on x, smoothed as Fs tanh(v / vs)" causality="parameter" variability="fixed">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="Fs[2]" valueReference="51" description="Coulomb friction on y, smoothed as Fs tanh(v / vs)" causality="parameter" variability="fixed">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="Fs[3]" valueReference="52" description="Coulomb friction on phi, smoothed as Fs tanh(v / vs)" causality="parameter" variability="fixed">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="vs[1]" valueReference="53" description="velocity scale of the Coulomb friction smoothing on x" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.001"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="vs[2]" valueReference="54" description="velocity scale of the Coulomb friction smoothing on y" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.001"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="vs[3]" valueReference="55" description="velocity scale of the Coulomb friction smoothing on phi" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.001"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="g" valueReference="56" description="gravity along -y" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="anchor[1].x" valueReference="57" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.12"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="anchor[1].y" valueReference="58" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.05"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="anchor[2].x" valueReference="59" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.12"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="anchor[2].y" valueReference="60" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.05"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="anchor[3].x" valueReference="61" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.12"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="anchor[3].y" valueReference="62" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.05"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="anchor[4].x" valueReference="63" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.12"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="anchor[4].y" valueReference="64" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed">
      <Real unit="m" start="1.05"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="attachment[1].x" valueReference="65" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.25"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="attachment[1].y" valueReference="66" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="attachment[2].x" valueReference="67" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.25"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="attachment[2].y" valueReference="68" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="attachment[3].x" valueReference="69" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="attachment[3].y" valueReference="70" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="attachment[4].x" valueReference="71" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="attachment[4].y" valueReference="72" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="x0" valueReference="73" description="initial x (at rest)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="y0" valueReference="74" description="initial y (at rest)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="phi0" valueReference="75" description="initial phi (at rest)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="pretension" valueReference="76" description="smallest cable tension of the initial static tension distribution" causality="parameter" variability="fixed">
      <Real unit="N" start="10"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="unilateral" valueReference="77" description="true: a cable cannot push (tension &gt;= 0); false: the paper&apos;s bilateral spring" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="solver" valueReference="78" description="internal solver: 1 = RK4 with step solver_step, 2 = Dormand-Prince 5(4) with rtol, atol (the default)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="solver_step" valueReference="79" description="largest RK4 step (the communication step is divided into equal steps)" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0001"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="rtol" valueReference="80" description="Dormand-Prince relative tolerance" causality="parameter" variability="fixed">
      <Real start="1e-11"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="atol" valueReference="81" description="Dormand-Prince absolute tolerance" causality="parameter" variability="fixed">
      <Real start="1e-13"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="der(x)" valueReference="82" description="dx/dt = vx" causality="local" variability="continuous" initial="calculated">
      <Real derivative="8" unit="m/s"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="der(y)" valueReference="83" description="dy/dt = vy" causality="local" variability="continuous" initial="calculated">
      <Real derivative="9" unit="m/s"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="der(phi)" valueReference="84" description="dphi/dt = omega" causality="local" variability="continuous" initial="calculated">
      <Real derivative="10" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="der(vx)" valueReference="85" description="dvx/dt from eq. 10" causality="local" variability="continuous" initial="calculated">
      <Real derivative="11" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="der(vy)" valueReference="86" description="dvy/dt from eq. 10" causality="local" variability="continuous" initial="calculated">
      <Real derivative="12" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="der(omega)" valueReference="87" description="domega/dt from eq. 10" causality="local" variability="continuous" initial="calculated">
      <Real derivative="13" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="der(q[1])" valueReference="88" description="dq_1/dt = qdot_1" causality="local" variability="continuous" initial="calculated">
      <Real derivative="30" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="der(q[2])" valueReference="89" description="dq_2/dt = qdot_2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="31" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="der(q[3])" valueReference="90" description="dq_3/dt = qdot_3" causality="local" variability="continuous" initial="calculated">
      <Real derivative="32" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="der(q[4])" valueReference="91" description="dq_4/dt = qdot_4" causality="local" variability="continuous" initial="calculated">
      <Real derivative="33" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="der(qdot[1])" valueReference="92" description="dqdot_1/dt from eq. 11" causality="local" variability="continuous" initial="calculated">
      <Real derivative="34" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="der(qdot[2])" valueReference="93" description="dqdot_2/dt from eq. 11" causality="local" variability="continuous" initial="calculated">
      <Real derivative="35" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="der(qdot[3])" valueReference="94" description="dqdot_3/dt from eq. 11" causality="local" variability="continuous" initial="calculated">
      <Real derivative="36" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="der(qdot[4])" valueReference="95" description="dqdot_4/dt from eq. 11" causality="local" variability="continuous" initial="calculated">
      <Real derivative="37" unit="rad/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="8 9 10"/>
      <Unknown index="15" dependencies="8 9 10"/>
      <Unknown index="16" dependencies="8 9 10"/>
      <Unknown index="17" dependencies="8 9 10"/>
      <Unknown index="18" dependencies="8 9 10 11 12 13"/>
      <Unknown index="19" dependencies="8 9 10 11 12 13"/>
      <Unknown index="20" dependencies="8 9 10 11 12 13"/>
      <Unknown index="21" dependencies="8 9 10 11 12 13"/>
      <Unknown index="22" dependencies="30"/>
      <Unknown index="23" dependencies="31"/>
      <Unknown index="24" dependencies="32"/>
      <Unknown index="25" dependencies="33"/>
      <Unknown index="26" dependencies="34"/>
      <Unknown index="27" dependencies="35"/>
      <Unknown index="28" dependencies="36"/>
      <Unknown index="29" dependencies="37"/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies="8 9 10 30"/>
      <Unknown index="39" dependencies="8 9 10 31"/>
      <Unknown index="40" dependencies="8 9 10 32"/>
      <Unknown index="41" dependencies="8 9 10 33"/>
    </Outputs>
    <Derivatives>
      <Unknown index="83" dependencies="11"/>
      <Unknown index="84" dependencies="12"/>
      <Unknown index="85" dependencies="13"/>
      <Unknown index="86" dependencies="8 9 10 30 31 32 33 11 5"/>
      <Unknown index="87" dependencies="8 9 10 30 31 32 33 12 6"/>
      <Unknown index="88" dependencies="8 9 10 30 31 32 33 13 7"/>
      <Unknown index="89" dependencies="34"/>
      <Unknown index="90" dependencies="35"/>
      <Unknown index="91" dependencies="36"/>
      <Unknown index="92" dependencies="37"/>
      <Unknown index="93" dependencies="8 9 10 30 34 1"/>
      <Unknown index="94" dependencies="8 9 10 31 35 2"/>
      <Unknown index="95" dependencies="8 9 10 32 36 3"/>
      <Unknown index="96" dependencies="8 9 10 33 37 4"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="8" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="9" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="10" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="11" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="12" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="13" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="14" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="15" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="16" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="17" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="18" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="19" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="20" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="21" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="22" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="23" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="24" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="25" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="26" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="27" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="28" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="29" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="30" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="31" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="32" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="33" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="34" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="35" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="36" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="37" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="38" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="39" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="40" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="41" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="83" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="84" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="85" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="86" dependencies="5 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="87" dependencies="6 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="88" dependencies="7 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="89" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="90" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="91" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="92" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="93" dependencies="1 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="94" dependencies="2 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="95" dependencies="3 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
      <Unknown index="96" dependencies="4 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CableRobotPlant" instantiationToken="{51ac62e5-2004-61d9-73ab-cfbeb4addb2e}" description="Planar cable-driven parallel robot with four elastic cables (Khosravi &amp; Taghirad, eqs. 10-11)" version="0.1.0" generationTool="cablerobot 0.1.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="CableRobotPlant" needsCompletedIntegratorStep="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"/>
  <CoSimulation modelIdentifier="CableRobotPlant" canHandleVariableCommunicationStepSize="true" hasEventMode="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"/>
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
    <Float64 name="time" valueReference="96" description="simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u" valueReference="0" description="motor torques u (hold cable i at tension tau with u_i = -r tau)" causality="input" variability="continuous" unit="N.m" start="0 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="Td[1]" valueReference="4" description="disturbance T_d on x" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="Td[2]" valueReference="5" description="disturbance T_d on y" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="Td[3]" valueReference="6" description="disturbance T_d on phi" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="x" valueReference="7" description="platform pose x" causality="output" variability="continuous" unit="m"/>
    <Float64 name="y" valueReference="8" description="platform pose y" causality="output" variability="continuous" unit="m"/>
    <Float64 name="phi" valueReference="9" description="platform pose phi" causality="output" variability="continuous" unit="rad"/>
    <Float64 name="vx" valueReference="10" description="platform rate dx/dt" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="vy" valueReference="11" description="platform rate dy/dt" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="omega" valueReference="12" description="platform rate dphi/dt" causality="output" variability="continuous" unit="rad/s"/>
    <Float64 name="L1" valueReference="13" description="lengths of the cables between anchors and platform" causality="output" variability="continuous" unit="m">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="L1dot" valueReference="17" description="dL1/dt = J xdot" causality="output" variability="continuous" unit="m/s">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="L2" valueReference="21" description="cable lengths at the motors: L0 + r q" causality="output" variability="continuous" unit="m">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="L2dot" valueReference="25" description="dL2/dt = r qdot" causality="output" variability="continuous" unit="m/s">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="q" valueReference="29" description="motor angles" causality="output" variability="continuous" unit="rad">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="qdot" valueReference="33" description="motor rates" causality="output" variability="continuous" unit="rad/s">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="tension" valueReference="37" description="cable tensions" causality="output" variability="continuous" unit="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="m" valueReference="41" description="platform mass" causality="parameter" variability="fixed" unit="kg" start="2.5"/>
    <Float64 name="Iz" valueReference="42" description="platform inertia about its centre of mass" causality="parameter" variability="fixed" unit="kg.m2" start="0.03"/>
    <Float64 name="Im" valueReference="43" description="inertia of each motor" causality="parameter" variability="fixed" unit="kg.m2" start="0.6"/>
    <Float64 name="r" valueReference="44" description="pulley radius" causality="parameter" variability="fixed" unit="m" start="0.035"/>
    <Float64 name="K" valueReference="45" description="axial stiffness of each cable" causality="parameter" variability="fixed" unit="N/m" start="1000"/>
    <Float64 name="D" valueReference="46" description="viscous damping of each motor" causality="parameter" variability="fixed" unit="N.m.s/rad" start="0"/>
    <Float64 name="Fd[1]" valueReference="47" description="viscous friction on x" causality="parameter" variability="fixed" unit="N.s/m" start="0"/>
    <Float64 name="Fd[2]" valueReference="48" description="viscous friction on y" causality="parameter" variability="fixed" unit="N.s/m" start="0"/>
    <Float64 name="Fd[3]" valueReference="49" description="viscous friction on phi" causality="parameter" variability="fixed" unit="N.m.s/rad" start="0"/>
    <Float64 name="Fs[1]" valueReference="50" description="Coulomb friction on x, smoothed as Fs tanh(v / vs)" causality="parameter" variability="fixed" unit="N" start="0"/>
    <Float64 name="Fs[2]" valueReference="51" description="Coulomb friction on y, smoothed as Fs tanh(v / vs)" causality="parameter" variability="fixed" unit="N" start="0"/>
    <Float64 name="Fs[3]" valueReference="52" description="Coulomb friction on phi, smoothed as Fs tanh(v / vs)" causality="parameter" variability="fixed" unit="N.m" start="0"/>
    <Float64 name="vs[1]" valueReference="53" description="velocity scale of the Coulomb friction smoothing on x" causality="parameter" variability="fixed" unit="m/s" start="0.001"/>
    <Float64 name="vs[2]" valueReference="54" description="velocity scale of the Coulomb friction smoothing on y" causality="parameter" variability="fixed" unit="m/s" start="0.001"/>
    <Float64 name="vs[3]" valueReference="55" description="velocity scale of the Coulomb friction smoothing on phi" causality="parameter" variability="fixed" unit="rad/s" start="0.001"/>
    <Float64 name="g" valueReference="56" description="gravity along -y" causality="parameter" variability="fixed" unit="m/s2" start="9.81"/>
    <Float64 name="anchor[1].x" valueReference="57" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.12"/>
    <Float64 name="anchor[1].y" valueReference="58" description="A_1, base anchor of cable 1 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.05"/>
    <Float64 name="anchor[2].x" valueReference="59" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.12"/>
    <Float64 name="anchor[2].y" valueReference="60" description="A_2, base anchor of cable 2 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.05"/>
    <Float64 name="anchor[3].x" valueReference="61" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.12"/>
    <Float64 name="anchor[3].y" valueReference="62" description="A_3, base anchor of cable 3 in the world frame" causality="parameter" variability="fixed" unit="m" start="-1.05"/>
    <Float64 name="anchor[4].x" valueReference="63" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.12"/>
    <Float64 name="anchor[4].y" valueReference="64" description="A_4, base anchor of cable 4 in the world frame" causality="parameter" variability="fixed" unit="m" start="1.05"/>
    <Float64 name="attachment[1].x" valueReference="65" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed" unit="m" start="-0.25"/>
    <Float64 name="attachment[1].y" valueReference="66" description="b_1, attachment point of cable 1 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="attachment[2].x" valueReference="67" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed" unit="m" start="-0.25"/>
    <Float64 name="attachment[2].y" valueReference="68" description="b_2, attachment point of cable 2 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="attachment[3].x" valueReference="69" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0.25"/>
    <Float64 name="attachment[3].y" valueReference="70" description="b_3, attachment point of cable 3 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="attachment[4].x" valueReference="71" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0.25"/>
    <Float64 name="attachment[4].y" valueReference="72" description="b_4, attachment point of cable 4 in the platform frame" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="x0" valueReference="73" description="initial x (at rest)" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="y0" valueReference="74" description="initial y (at rest)" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="phi0" valueReference="75" description="initial phi (at rest)" causality="parameter" variability="fixed" unit="rad" start="0"/>
    <Float64 name="pretension" valueReference="76" description="smallest cable tension of the initial static tension distribution" causality="parameter" variability="fixed" unit="N" start="10"/>
    <Boolean name="unilateral" valueReference="77" description="true: a cable cannot push (tension &gt;= 0); false: the paper&apos;s bilateral spring" causality="parameter" variability="fixed" start="true"/>
    <Int32 name="solver" valueReference="78" description="internal solver: 1 = RK4 with step solver_step, 2 = Dormand-Prince 5(4) with rtol, atol (the default)" causality="parameter" variability="fixed" min="1" max="2" start="2"/>
    <Float64 name="solver_step" valueReference="79" description="largest RK4 step (the communication step is divided into equal steps)" causality="parameter" variability="fixed" unit="s" start="0.0001"/>
    <Float64 name="rtol" valueReference="80" description="Dormand-Prince relative tolerance" causality="parameter" variability="fixed" start="1e-11"/>
    <Float64 name="atol" valueReference="81" description="Dormand-Prince absolute tolerance" causality="parameter" variability="fixed" start="1e-13"/>
    <Float64 name="der(x)" valueReference="82" description="dx/dt = vx" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="7"/>
    <Float64 name="der(y)" valueReference="83" description="dy/dt = vy" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="8"/>
    <Float64 name="der(phi)" valueReference="84" description="dphi/dt = omega" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="9"/>
    <Float64 name="der(vx)" valueReference="85" description="dvx/dt from eq. 10" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="10"/>
    <Float64 name="der(vy)" valueReference="86" description="dvy/dt from eq. 10" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="11"/>
    <Float64 name="der(omega)" valueReference="87" description="domega/dt from eq. 10" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="12"/>
    <Float64 name="der(q)" valueReference="88" description="dq/dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="29">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="der(qdot)" valueReference="92" description="dqdot/dt" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="33">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="eventIndicators" valueReference="97" description="the event indicators: an event happens where one changes sign" causality="local" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies="7 8 9"/>
    <Output valueReference="17" dependencies="7 8 9 10 11 12"/>
    <Output valueReference="21" dependencies="29"/>
    <Output valueReference="25" dependencies="33"/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="37" dependencies="7 8 9 29"/>
    <ContinuousStateDerivative valueReference="82" dependencies="10"/>
    <ContinuousStateDerivative valueReference="83" dependencies="11"/>
    <ContinuousStateDerivative valueReference="84" dependencies="12"/>
    <ContinuousStateDerivative valueReference="85" dependencies="4 7 8 9 10 29"/>
    <ContinuousStateDerivative valueReference="86" dependencies="5 7 8 9 11 29"/>
    <ContinuousStateDerivative valueReference="87" dependencies="6 7 8 9 12 29"/>
    <ContinuousStateDerivative valueReference="88" dependencies="33"/>
    <ContinuousStateDerivative valueReference="92" dependencies="0 7 8 9 29 33"/>
    <InitialUnknown valueReference="7" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="8" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="9" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="10" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="11" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="12" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="13" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="17" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="21" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="25" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="29" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="33" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="37" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="82" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="83" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="84" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="85" dependencies="4 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="86" dependencies="5 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="87" dependencies="6 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="88" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <InitialUnknown valueReference="92" dependencies="0 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81"/>
    <EventIndicator valueReference="97"/>
  </ModelStructure>
</fmiModelDescription>

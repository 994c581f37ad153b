<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="VehiclePlant" guid="{f0f1bd6c-2de7-8911-66cd-c32986842162}" description="Vehicle plant for path-following studies: single-track (paper eq. 1-4) or two-track with MF 5.2 combined-slip tyres, load transfer, aero, grade and actuators" author="pathfmu developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="pathfmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="VehiclePlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/rad">
      <BaseUnit kg="1" m="1" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings (always reported when enabled)"/>
    <Category name="logStatusDiscard" description="Discarded steps and the reason"/>
    <Category name="logStatusError" description="Errors: invalid calls, arguments and failed computations (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors, e.g. an internal panic (always logged)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Model events: initialization summary, parameter changes"/>
    <Category name="logPlant" description="Plant parameter summary at initialization"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" tolerance="1e-6" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="delta_cmd" valueReference="0" description="Commanded front road-wheel angle, + left (before the steering actuator)" causality="input" variability="continuous">
      <Real unit="rad" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="Fx_cmd" valueReference="1" description="Commanded total longitudinal force, + drive, - brake (before the powertrain/brake actuator)" causality="input" variability="continuous">
      <Real unit="N" min="-60000" max="60000" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="mu" valueReference="2" description="Road friction coefficient (scales the tyres&apos; LMUX/LMUY; may change during a run)" causality="input" variability="continuous">
      <Real unit="1" min="0.05" max="1.5" start="1"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="grade" valueReference="3" description="Road grade angle, + uphill" causality="input" variability="continuous">
      <Real unit="rad" min="-0.35" max="0.35" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="X" valueReference="4" description="Ground x position of the centre of gravity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="Y" valueReference="5" description="Ground y position of the centre of gravity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="psi" valueReference="6" description="Yaw angle (counter-clockwise from ground x), not wrapped" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="vx" valueReference="7" description="Longitudinal velocity in body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="vy" valueReference="8" description="Lateral velocity in body axes, + left" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="r" valueReference="9" description="Yaw rate, + counter-clockwise" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="ax" valueReference="10" description="Longitudinal acceleration in body axes (dvx/dt - r*vy)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="ay" valueReference="11" description="Lateral acceleration in body axes (dvy/dt + r*vx)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="delta" valueReference="12" description="Actual front road-wheel angle after the steering actuator" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="beta" valueReference="13" description="Body side-slip angle atan2(vy, vx)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="Fx" valueReference="14" description="Actual total longitudinal tyre force (after actuator and friction)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="Fz_fl" valueReference="15" description="Vertical load of the front left wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="Fz_fr" valueReference="16" description="Vertical load of the front right wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="Fz_rl" valueReference="17" description="Vertical load of the rear left wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="Fz_rr" valueReference="18" description="Vertical load of the rear right wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="kappa_fl" valueReference="19" description="Longitudinal slip of the front left tyre (relaxed; 0 for model 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="kappa_fr" valueReference="20" description="Longitudinal slip of the front right tyre (relaxed; 0 for model 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="kappa_rl" valueReference="21" description="Longitudinal slip of the rear left tyre (relaxed; 0 for model 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="kappa_rr" valueReference="22" description="Longitudinal slip of the rear right tyre (relaxed; 0 for model 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="alpha_fl" valueReference="23" description="Slip angle of the front left tyre, + gives a leftward force (paper eq. 4 sign)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="alpha_fr" valueReference="24" description="Slip angle of the front right tyre, + gives a leftward force (paper eq. 4 sign)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="alpha_rl" valueReference="25" description="Slip angle of the rear left tyre, + gives a leftward force (paper eq. 4 sign)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="alpha_rr" valueReference="26" description="Slip angle of the rear right tyre, + gives a leftward force (paper eq. 4 sign)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="util_fl" valueReference="27" description="Tyre utilisation |F|/(mu Fz) of the front left tyre" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="util_fr" valueReference="28" description="Tyre utilisation |F|/(mu Fz) of the front right tyre" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="util_rl" valueReference="29" description="Tyre utilisation |F|/(mu Fz) of the rear left tyre" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="util_rr" valueReference="30" description="Tyre utilisation |F|/(mu Fz) of the rear right tyre" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="util_max" valueReference="31" description="Largest tyre utilisation of the four tyres" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="omega_fl" valueReference="32" description="Spin speed of the front left wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="omega_fr" valueReference="33" description="Spin speed of the front right wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="omega_rl" valueReference="34" description="Spin speed of the rear left wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="omega_rr" valueReference="35" description="Spin speed of the rear right wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="model" valueReference="36" description="Vehicle model: 1 = single-track with linear tyres (paper eq. 1-4), 2 = two-track with MF 5.2 combined-slip tyres" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="m" valueReference="37" description="Total vehicle mass (CarSim C-Class 1412 kg; the paper&apos;s runs use 1410 kg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="200" max="10000" start="1412"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="Iz" valueReference="38" description="Yaw moment of inertia of the whole vehicle (C-Class sprung 1536.7 plus unsprung masses)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="100" max="20000" start="1964"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="lf" valueReference="39" description="Distance from the centre of gravity to the front axle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.2" max="5" start="1.06"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="lr" valueReference="40" description="Distance from the centre of gravity to the rear axle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.2" max="5" start="1.85"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="Cf" valueReference="41" description="Front axle cornering stiffness of the single-track model (model = 1, paper eq. 4); model 2 ignores it (warning at initialization): scale its tyres&apos; cornering stiffness with tyre_lky" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="1000" max="1000000" start="160000"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="Cr" valueReference="42" description="Rear axle cornering stiffness of the single-track model (model = 1, paper eq. 4); model 2 ignores it (warning at initialization): scale its tyres&apos; cornering stiffness with tyre_lky" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="1000" max="1000000" start="103500"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="X0" valueReference="43" description="Initial ground x position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="Y0" valueReference="44" description="Initial ground y position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="psi0" valueReference="45" description="Initial yaw angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-10" max="10" start="0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="vx0" valueReference="46" description="Initial longitudinal speed (wheels rolling freely)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="80" start="20"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="dt_max" valueReference="47" description="Largest internal substep (explicit midpoint by default, RK4 with integrator = 1); each doStep uses ceil(h/dt_max) equal substeps" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.00001" max="0.01" start="0.001"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="track_f" valueReference="48" description="Front track width (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.5" max="3" start="1.675"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="track_r" valueReference="49" description="Rear track width (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.5" max="3" start="1.675"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="h_cg" valueReference="50" description="Height of the centre of gravity (load transfer, model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="2" start="0.54"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="r_wheel" valueReference="51" description="Effective wheel rolling radius" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="1" start="0.325"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="Iw" valueReference="52" description="Spin inertia of one wheel (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.05" max="20" start="0.9"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="rho_air" valueReference="53" description="Air density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0" max="2" start="1.206"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="CdA" valueReference="54" description="Drag coefficient times frontal area (aero drag 0.5 rho CdA v|v|)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" max="10" start="0.66"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="f_roll" valueReference="55" description="Rolling resistance coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="0.1" start="0.01"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="v_roll" valueReference="56" description="Speed scale of the smooth sign of rolling resistance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.01" max="5" start="0.1"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="tau_load" valueReference="57" description="First-order lag of the load transfer (stands in for roll/pitch dynamics, model 2); must be &gt;= dt_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="2" start="0.1"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="roll_share_f" valueReference="58" description="Front share of the lateral load transfer (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.55"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="drive_share_f" valueReference="59" description="Front share of the drive torque (1 = front-wheel drive; model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="steer_delay" valueReference="60" description="Steering actuator dead time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="steer_tau" valueReference="61" description="Steering actuator first-order lag" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="2" start="0.1"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="steer_rate_max" valueReference="62" description="Road-wheel steering rate limit (30 deg/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.01" max="10" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="steer_max" valueReference="63" description="Road-wheel angle limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.01" max="1.2" start="0.6"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="fx_delay" valueReference="64" description="Dead time of the longitudinal force command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="fx_tau" valueReference="65" description="First-order lag of the longitudinal force command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="2" start="0.1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="brake_omega_eps" valueReference="66" description="Wheel speed scale eps of the smooth brake sign: brake torque Tb tanh(omega/eps) (model 2), brake force Fx tanh(vx/(eps r_wheel)) (model 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.01" max="100" start="2"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="v_low" valueReference="67" description="Below this speed the low-speed tyre treatment blends in (no 1/v singularity)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.01" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="c_low" valueReference="68" description="Tyre slip-velocity damping at standstill (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="100000" start="3000"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="tyre_lmux" valueReference="69" description="MF 5.2 scale factor LMUX of the longitudinal friction (multiplied by the input mu; model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="tyre_lmuy" valueReference="70" description="MF 5.2 scale factor LMUY of the lateral friction (multiplied by the input mu; model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="tyre_lkx" valueReference="71" description="MF 5.2 scale factor LKX of the longitudinal slip stiffness (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="tyre_lky" valueReference="72" description="MF 5.2 scale factor LKY of the cornering stiffness (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="h_max" valueReference="73" description="Largest communication step per fmi2DoStep; a larger step is refused with fmi2Error before any work (each doStep runs ceil(h/dt_max) substeps, so this bounds the work of one call)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.001" max="100000" start="1000"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="integrator" valueReference="74" description="Method of each internal substep: 1 = classical RK4 (4 derivative evaluations per substep), 2 = explicit midpoint, second order, the default (2 evaluations: half the cost of model 2; error against RK4 in docs/plant.md, Performance)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PathController" guid="{bce9a704-6cb1-a88f-f94c-e4b0e4439b84}" description="Integrated lateral + longitudinal path-following controller: curvature-preview feedforward, robust H-infinity LMI state feedback synthesised in the FMU, steering/rollover limits, RBF-NN adaptive sliding-mode speed control, safe speed profile; and baselines" author="pathfmu developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="pathfmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PathController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad.s2/m">
      <BaseUnit m="-1" s="2" rad="1"/>
    </Unit>
    <Unit name="m.s">
      <BaseUnit m="1" s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings (always reported when enabled)"/>
    <Category name="logStatusDiscard" description="Discarded steps and the reason"/>
    <Category name="logStatusError" description="Errors: invalid calls, arguments and failed computations (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors, e.g. an internal panic (always logged)"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Model events: initialization summary, parameter changes"/>
    <Category name="logSynthesis" description="LMI synthesis summary: status, iterations, time, gamma, gains, verification margins"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="12" tolerance="1e-6" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="X" valueReference="0" description="Measured ground x position of the CG (plant output X)" causality="input" variability="continuous">
      <Real unit="m" min="-10000000" max="10000000" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="Y" valueReference="1" description="Measured ground y position of the CG (plant output Y)" causality="input" variability="continuous">
      <Real unit="m" min="-10000000" max="10000000" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="psi" valueReference="2" description="Measured yaw angle (plant output psi, not wrapped)" causality="input" variability="continuous">
      <Real unit="rad" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="vx" valueReference="3" description="Measured longitudinal velocity (plant output vx)" causality="input" variability="continuous">
      <Real unit="m/s" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="vy" valueReference="4" description="Measured lateral velocity, + left (plant output vy)" causality="input" variability="continuous">
      <Real unit="m/s" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="r" valueReference="5" description="Measured yaw rate (plant output r)" causality="input" variability="continuous">
      <Real unit="rad/s" min="-50" max="50" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="delta_cmd" valueReference="6" description="Front road-wheel angle command after the limits (eq. 37-39), to the plant&apos;s delta_cmd" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="Fx_cmd" valueReference="7" description="Total longitudinal force command (eq. 45 / 58), to the plant&apos;s Fx_cmd" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="e_y" valueReference="8" description="Lateral error to the closest path point, + vehicle left of the path (eq. 10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="e_psi" valueReference="9" description="Heading error psi - psi_d wrapped to (-pi, pi] (eq. 10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="s" valueReference="10" description="Arc length of the closest path point" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="kappa" valueReference="11" description="Path curvature at s" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="kappa_preview" valueReference="12" description="Mean curvature over the preview window used by the feedforward (eq. 8, errata 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="vx_ref" valueReference="13" description="Reference speed from the safe speed profile (eq. 51-57)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="ax_ref" valueReference="14" description="Reference acceleration from the safe speed profile" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="e_x" valueReference="15" description="Speed error vx_ref - vx (eq. 44)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="delta_ffw" valueReference="16" description="Feedforward steering angle (eq. 9, errata 1-3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="delta_fb" valueReference="17" description="Feedback steering angle (eq. 36, or the baseline&apos;s law)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="delta_limit" valueReference="18" description="Magnitude bound on the steering command (eq. 38-39, errata 16)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="m_hat" valueReference="19" description="Mass estimate 1/tau_hat (eq. 41; controller 2: m_nom)" causality="output" variability="continuous" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="w5_hat" valueReference="20" description="Disturbance estimate w5_hat (eq. 41; controller 2: 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="S" valueReference="21" description="Sliding variable S = e_x + xi * int(e_x) (eq. 44)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="int_ex" valueReference="22" description="Integral of the speed error (anti-windup clamped)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="path_end" valueReference="23" description="The vehicle has reached the end of the path (then, per path_end_mode: 1 = it follows the end tangent and brakes to a stop; 2 = the next doStep returns fmi2Discard with fmi2Terminated = true)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="controller" valueReference="24" description="1 = the paper&apos;s integrated controller (robust LMI + RBF-SMC), 2 = the paper&apos;s controller 2 (LMI with Cf/Cr uncertainty only + exponential-reaching SMC, eq. 58), 3 = LQR + feedforward, 4 = Stanley + feedforward, 5 = linear time-varying MPC of the steering (QP per sample, curvature preview, steering actuator model) + the RBF-SMC speed loop" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="path" valueReference="25" description="Reference path: &apos;dlc&apos; (double lane change), &apos;ramp&apos; (highway exit), &apos;iso3888_2&apos; (ISO 3888-2 obstacle-avoidance lane change), &apos;slalom&apos; (18 m slalom), a CSV file (columns x,y with header) or an OpenDRIVE file (*.xodr, lane chosen by road_id and lane_id); relative file names are looked up in the FMU&apos;s resources, then the working directory" causality="parameter" variability="fixed" initial="exact">
      <String start="dlc"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="formulation" valueReference="26" description="LMI formulation: 1 = exact vertex LMIs (errata 11), 2 = the paper&apos;s Theorem 1 as printed (eq. 28; infeasible for the paper&apos;s uncertainty set, errata 10)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="smc2_literal" valueReference="27" description="Controller 2 uses eq. 58 literally (eta, k_s in N) instead of the fair reading scaled by m_nom (errata 21)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="gamma_star" valueReference="28" description="Optimal H-infinity level gamma* of the LMI synthesis, the paper&apos;s (lateral_design = 1) or the actuator-aware one (lateral_design = 2) (0 for controllers 3-5)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="gamma" valueReference="29" description="H-infinity level certified by the gains: gamma_factor * gamma* (lateral_design = 1) or aware_gamma_factor * aware_backoff * gamma* (lateral_design = 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="synthesis_time" valueReference="30" description="Wall-clock time of the synthesis including verification" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="synthesis_iterations" valueReference="31" description="Interior-point iterations of the synthesis" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="lmi_max_eig" valueReference="32" description="Largest eigenvalue over all rebuilt LMIs (a posteriori check, must be &lt; 0; scaled units with lateral_design = 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="closed_loop_max_re" valueReference="33" description="Largest closed-loop eigenvalue real part over the frozen parameter grid (must be &lt; 0; lateral_design = 1: the sampled check of lateral_design = 2 is aware_sampled_max_radius)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="K1_ey" valueReference="34" description="Vertex gain K1 (vx_min, 1/vx_min) on ey (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="K1_epsi" valueReference="35" description="Vertex gain K1 (vx_min, 1/vx_min) on epsi (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="K1_vy" valueReference="36" description="Vertex gain K1 (vx_min, 1/vx_min) on vy (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="K1_r" valueReference="37" description="Vertex gain K1 (vx_min, 1/vx_min) on r (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="K2_ey" valueReference="38" description="Vertex gain K2 (vx_min, 1/vx_max) on ey (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="K2_epsi" valueReference="39" description="Vertex gain K2 (vx_min, 1/vx_max) on epsi (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="K2_vy" valueReference="40" description="Vertex gain K2 (vx_min, 1/vx_max) on vy (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="K2_r" valueReference="41" description="Vertex gain K2 (vx_min, 1/vx_max) on r (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="K3_ey" valueReference="42" description="Vertex gain K3 (vx_max, 1/vx_min) on ey (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="K3_epsi" valueReference="43" description="Vertex gain K3 (vx_max, 1/vx_min) on epsi (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="K3_vy" valueReference="44" description="Vertex gain K3 (vx_max, 1/vx_min) on vy (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="K3_r" valueReference="45" description="Vertex gain K3 (vx_max, 1/vx_min) on r (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="K4_ey" valueReference="46" description="Vertex gain K4 (vx_max, 1/vx_max) on ey (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="K4_epsi" valueReference="47" description="Vertex gain K4 (vx_max, 1/vx_max) on epsi (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="K4_vy" valueReference="48" description="Vertex gain K4 (vx_max, 1/vx_max) on vy (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="K4_r" valueReference="49" description="Vertex gain K4 (vx_max, 1/vx_max) on r (eq. 36; delta_fb = sum h_i K_i x; lateral_design = 1, see aware_K* for 2)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="v_cruise" valueReference="50" description="Desired speed where curvature and friction allow (safe speed profile cap, eq. 53)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.5" max="60" start="25"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="mu_est" valueReference="51" description="Friction estimate for the feedforward yaw-rate limit (eq. 9) and the safe speed profile (eq. 51-57)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.05" max="1.5" start="0.75"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="m_nom" valueReference="52" description="Design mass: feedforward gradient G (eq. 6), initial mass estimate, controller 2&apos;s eq. 58" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="200" max="10000" start="1200"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="Iz_nom" valueReference="53" description="Design yaw inertia (controller 2 and LQR design model)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="100" max="20000" start="1081"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="m_min" valueReference="54" description="Smallest mass of the robust design box (eq. 15, errata 5) and of the mass estimate&apos;s band (errata 19); must be &lt;= m_max (controller 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="200" max="10000" start="1200"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="m_max" valueReference="55" description="Largest mass of the robust design box (eq. 15, errata 5) and of the mass estimate&apos;s band (errata 19)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="200" max="10000" start="1600"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="Iz_min" valueReference="56" description="Smallest yaw inertia of the robust design box (eq. 16, errata 5); must be &lt;= Iz_max (controller 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="100" max="20000" start="1081"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="Iz_max" valueReference="57" description="Largest yaw inertia of the robust design box (eq. 16, errata 5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="100" max="20000" start="1900"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="lf" valueReference="58" description="Design distance CG to front axle (eq. 4, 12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.2" max="5" start="1.06"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="lr" valueReference="59" description="Design distance CG to rear axle (eq. 4, 12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.2" max="5" start="1.85"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="Cf0" valueReference="60" description="Nominal front axle cornering stiffness (eq. 14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="1000" max="1000000" start="160000"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="Cr0" valueReference="61" description="Nominal rear axle cornering stiffness (eq. 14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="1000" max="1000000" start="103500"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="C_unc" valueReference="62" description="Relative cornering-stiffness uncertainty C~/C0 (eq. 14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="0.9" start="0.3"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="h_g" valueReference="63" description="CG height for the rollover steering limit (eq. 38, errata 16)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.05" max="3" start="0.54"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="track" valueReference="64" description="Track width b for the rollover steering limit (eq. 38, errata 16)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.5" max="3" start="1.675"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="vx_min" valueReference="65" description="Lower end of the speed-scheduling polytope (eq. 18); must be &lt; vx_max (controllers 1-3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.5" max="79.5" start="5"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="vx_max" valueReference="66" description="Upper end of the speed-scheduling polytope (eq. 18); must be &gt; vx_min (controllers 1-3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1" max="80" start="30"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="gamma_factor" valueReference="67" description="gamma = gamma_factor * gamma* in the regularised synthesis (errata 12); raised automatically (x1.25 up to 20) until the loop is stable with the 0.1 s steering lag and 0.05 s dead time (errata 14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1.01" max="20" start="2.5"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="t_preview" valueReference="68" description="Feedforward preview time (eq. 7-8, errata 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="5" start="0.3"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="S_delta" valueReference="69" description="Steering safety factor (eq. 39)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="1" start="0.9"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="sf_v" valueReference="70" description="Speed safety factor (eq. 53)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="1" start="0.9"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="sf_ax" valueReference="71" description="Acceleration safety factor (eq. 55)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="1" start="0.85"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="delta_max" valueReference="72" description="Steering-system limit (eq. 39)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.01" max="1.2" start="0.6"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="drive_share" valueReference="73" description="Load share of the driven axle for traction in the speed profile (errata 23)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.05" max="1" start="0.64"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="ax_max" valueReference="74" description="Comfort cap on the speed profile&apos;s |ax|" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.1" max="15" start="3"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="Fx_max" valueReference="75" description="Largest drive force command (0: no drive force)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" max="100000" start="8000"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="Fx_min" valueReference="76" description="Most negative (braking) force command (0: no braking)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="-100000" max="0" start="-15000"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="xi" valueReference="77" description="xi of the sliding surface S = e_x + xi * int(e_x) (eq. 44; 0: S = e_x)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="100" start="1"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="eta" valueReference="78" description="Reaching term eta (eq. 45; eq. 58 per smc2_literal); eta and k_s must not both be 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="100" start="0.2"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="k_s" valueReference="79" description="Proportional reaching gain k_s (eq. 45); eta and k_s must not both be 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="100" start="1.5"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="phi" valueReference="80" description="Boundary layer of sat(S/phi) replacing sgn (errata 20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0001" max="10" start="0.05"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="int_max" valueReference="81" description="Anti-windup clamp of |int(e_x)| (0: no integral)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="1000" start="5"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="sigma_w" valueReference="82" description="w5 adaptation gain sigma_w (eq. 49), per m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="10000" start="5"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="sigma_m" valueReference="83" description="tau adaptation gain sigma_m (eq. 49 with Fx, errata 19), s2/(kg2.m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="1e-6"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="rbf_step_e" valueReference="84" description="Spacing of the RBF node centres along e_x (eq. 42)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.001" max="100" start="0.5"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="rbf_step_i" valueReference="85" description="Spacing of the RBF node centres along int(e_x) (eq. 42)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="100" start="0.5"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="rbf_width" valueReference="86" description="Gaussian width b of the RBF nodes (eq. 42, errata 17)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="100" start="1"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="dead_zone" valueReference="87" description="No adaptation while |S| &lt;= dead_zone (errata 20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="10" start="0.005"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="leakage" valueReference="88" description="Leakage of the adaptive weights towards their initial values" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="w_max" valueReference="89" description="Projection bound of the w5 weights (0: no disturbance estimate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="100" start="3"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="lqr_q_ey" valueReference="90" description="LQR baseline weight on e_y^2 (controller 3), 1/m2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1e-6" max="1000000" start="0.05"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="lqr_q_epsi" valueReference="91" description="LQR baseline weight on e_psi^2 (controller 3), 1/rad2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1e-6" max="1000000" start="1"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="lqr_q_vy" valueReference="92" description="LQR baseline weight on v_y^2 (controller 3), s2/m2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="lqr_q_r" valueReference="93" description="LQR baseline weight on r^2 (controller 3), s2/rad2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="lqr_r" valueReference="94" description="LQR baseline weight on delta_fb^2 (controller 3), 1/rad2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1e-6" max="1000000" start="10"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="k_stanley" valueReference="95" description="Stanley baseline cross-track gain (controller 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100" start="1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="k_soft" valueReference="96" description="Stanley baseline softening speed (controller 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.001" max="100" start="1"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="k_yaw" valueReference="97" description="Stanley baseline yaw-rate damping (controller 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10" start="0.05"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="profile_smoothing" valueReference="98" description="Window of the safe speed profile&apos;s smoothing (moving minimum then moving average; never above the unsmoothed profile)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="200" start="10"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="steer_tau" valueReference="99" description="First-order lag of the steering actuator the controller is told about (read by the actuator-aware designs and the MPC, controller 5; default = the plant&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="2" start="0.1"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="steer_delay" valueReference="100" description="Dead time of the steering actuator the controller is told about (read by the actuator-aware designs and the MPC, controller 5; default = the plant&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="steer_rate_max" valueReference="101" description="Road-wheel steering-rate limit the controller is told about (30 deg/s = the plant&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.01" max="10" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="lateral_design" valueReference="102" description="Lateral design of controllers 1 and 2: 1 = the paper&apos;s robust LMI state feedback (errata-corrected), 2 = the actuator-aware design (docs/controller.md section 7)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="aware_vx_min" valueReference="103" description="Lower end of the actuator-aware design&apos;s speed triangle (lateral_design = 2, lqr_actuator)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.5" max="79.5" start="8"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="aware_vx_max" valueReference="104" description="Upper end of the actuator-aware design&apos;s speed triangle; must exceed aware_vx_min" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1" max="80" start="30"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="aware_gamma_factor" valueReference="105" description="f in gamma = f * gamma* of the actuator-aware synthesis&apos; minimum-gain-energy step (errata 12), before the back-off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1.01" max="20" start="1.8"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="aware_tol_ey" valueReference="106" description="Lateral-error tolerance of the actuator-aware design&apos;s performance output (Bryson&apos;s rule)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0001" max="10" start="0.05"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="aware_tol_epsi" valueReference="107" description="Heading-error tolerance of the actuator-aware design (Bryson&apos;s rule; 0.5 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.00001" max="1" start="0.008727"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="aware_tol_delta" valueReference="108" description="Feedback-steering tolerance of the actuator-aware design (Bryson&apos;s rule)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0001" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="aware_tol_tint" valueReference="109" description="Time scale of the integral of e_y in the actuator-aware design&apos;s performance output" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="adapt_stiffness" valueReference="110" description="The actuator-aware design estimates the cornering stiffness online for its feedforward" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="adapt_min" valueReference="111" description="Lower bound of the stiffness estimate as a factor of the nominal ratios (below the certified box on purpose)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="1" start="0.15"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="adapt_max" valueReference="112" description="Upper bound of the stiffness estimate as a factor of the nominal ratios" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1" max="10" start="1.5"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="adapt_t_forget" valueReference="113" description="Forgetting time constant of the stiffness estimate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.1" max="1000" start="1.5"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="adapt_alpha_min" valueReference="114" description="Smallest filtered slip angle that updates the stiffness estimate (excitation gate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0" max="0.5" start="0.004"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="ff_inverse" valueReference="115" description="The actuator-aware feedforward inverts the single-track model along the path (false: steady state of the previewed curvature)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="lqr_actuator" valueReference="116" description="Controller 3 is the LQR on the actuator-augmented error model with steady-state-compensated errors (false: the plain LQR)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="sample_time" valueReference="117" description="Sample time the actuator-aware design is certified for (the communication step)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="1" start="0.01"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="mpc_q_ey" valueReference="118" description="MPC (controller 5) weight on e_y^2 per prediction step, 1/m2; default 1/(0.05 m)^2 (Bryson&apos;s rule)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1e-6" max="1000000000" start="399.99999999999994"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="mpc_q_epsi" valueReference="119" description="MPC weight on (e_psi - e_psi_ref)^2 per step, e_psi_ref = -beta_ss, 1/rad2; default 1/(0.125 deg)^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1000000000" start="210099.60640075163"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="mpc_r" valueReference="120" description="MPC weight on (u - delta_ref)^2 per step, delta_ref = (L + K_us vx^2) rho, 1/rad2; default 1/(0.05 rad)^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1e-6" max="1000000000" start="399.99999999999994"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="mpc_r_rate" valueReference="121" description="MPC weight on the planned steering rate ((u_k - u_k-1)/mpc_dt)^2 per step, s2/rad2; default 1/(30 deg/s)^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1000000000" start="3.6475626111241604"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="mpc_horizon" valueReference="122" description="MPC prediction horizon N in steps of mpc_dt (a whole number)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1" max="200" start="40"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="mpc_dt" valueReference="123" description="MPC prediction step (exact zero-order-hold discretisation per speed)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.005" max="0.5" start="0.05"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="mpc_max_iter" valueReference="124" description="MPC interior-point iteration budget per sample (a whole number); a QP not solved within it gives the fallback command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1" max="1000" start="50"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="mpc_time_limit" valueReference="125" description="MPC wall-clock budget per QP, 0 = none (a simulation&apos;s result then does not depend on the machine&apos;s load)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10" start="0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="road_id" valueReference="126" description="Road of an OpenDRIVE path (path = &apos;*.xodr&apos;) to follow: the id attribute of a &lt;road&gt;; &apos;&apos; = the first road outside junctions" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="lane_id" valueReference="127" description="Lane of that road whose centre line is the path (&lt; 0 right of the reference line, &gt; 0 left); 0 = the outermost driving lane on the traffic side" causality="parameter" variability="fixed" initial="exact">
      <Integer min="-100" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="reuse_synthesis" valueReference="128" description="Reuse a verified synthesis of an earlier instance in this process whose design inputs are bit-identical (same gains, no new solve; calculated parameter synthesis_reused); false: always solve" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="lmi_solver" valueReference="129" description="SDP solver of the paper&apos;s LMI design (lateral_design = 1, controllers 1 and 2): 1 = clarabel, 2 = the native dense interior-point solver of the actuator-aware design (the same LMIs and verification, several times faster; gamma* and gains agree with clarabel&apos;s to the solver tolerance)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="mpc_fallbacks" valueReference="130" description="MPC (controller 5): samples so far whose QP failed (status other than Solved/AlmostSolved, budget exhausted, non-finite) and which used the fallback command; 0 for controllers 1-4" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="mpc_iterations" valueReference="131" description="MPC (controller 5): interior-point iterations of this sample&apos;s QP; 0 for controllers 1-4" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="aware_backoff" valueReference="132" description="Rung of the back-off ladder the verification accepted: gamma = aware_gamma_factor * aware_backoff * gamma* (1 = the first rung) (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="aware_q_min_eig" valueReference="133" description="Smallest eigenvalue of the common Lyapunov matrix Q in scaled units (a posteriori check, must be &gt; 0) (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="aware_sampled_max_radius" valueReference="134" description="Largest spectral radius of the exact sampled closed loop with the told actuator over the frozen parameter grid (must be &lt; 1) (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="aware_cert_tau_min" valueReference="135" description="Smallest steering lag of the actuator box the sampled closed loop was verified for (the told steer_tau lies inside) (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="aware_cert_tau_max" valueReference="136" description="Largest steering lag of the verified actuator box (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="aware_cert_delay_min" valueReference="137" description="Smallest steering dead time of the verified actuator box (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="aware_cert_delay_max" valueReference="138" description="Largest steering dead time of the verified actuator box (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="aware_coverage_radius" valueReference="139" description="Largest spectral radius of the sampled closed loop inside the verified actuator box (&lt; 1) (lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="aware_int_ey" valueReference="140" description="Integral of e_y of the actuator-aware law (frozen while the command saturates or |e_y| &gt; 2 aware_tol_ey); 0 for the other laws" causality="output" variability="continuous" initial="calculated">
      <Real unit="m.s"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="Cf_hat" valueReference="141" description="Front axle cornering stiffness the actuator-aware feedforward uses: the online estimate of C_f/m (lateral equation) times m_nom, or Cf0 with adapt_stiffness = false; 0 for the other laws" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="Cr_hat" valueReference="142" description="Rear axle cornering stiffness in use, C_r/m (lateral equation) times m_nom; 0 for the other laws" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="Cf_hat_yaw" valueReference="143" description="Front axle cornering stiffness in use from the yaw equation, C_f/Iz times Iz_nom; 0 for the other laws" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="Cr_hat_yaw" valueReference="144" description="Rear axle cornering stiffness in use from the yaw equation, C_r/Iz times Iz_nom; 0 for the other laws" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="K_us_hat" valueReference="145" description="Understeer gradient of the stiffness in use (errata 1); 0 for the other laws" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad.s2/m"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="stiffness_outside_box" valueReference="146" description="The stiffness estimate lies outside the box the feedback is certified for: the plant looks outside the certificate (a warning is logged the first time)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="sample_time_mismatch" valueReference="147" description="The communication step differs from sample_time, the step the actuator-aware design is certified for (a warning is logged the first time)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="synthesis_reused" valueReference="148" description="1 when the gains come from an earlier verified synthesis of this process with bit-identical design inputs (reuse_synthesis; synthesis_time is then that synthesis&apos; time), 0 when they were solved here" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="aware_K1_int_ey" valueReference="149" description="Actuator-aware vertex gain K1 (speed-triangle vertex 1) on int_ey (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="aware_K1_ey" valueReference="150" description="Actuator-aware vertex gain K1 (speed-triangle vertex 1) on ey (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="aware_K1_epsi" valueReference="151" description="Actuator-aware vertex gain K1 (speed-triangle vertex 1) on epsi (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="aware_K1_vy" valueReference="152" description="Actuator-aware vertex gain K1 (speed-triangle vertex 1) on vy (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="aware_K1_r" valueReference="153" description="Actuator-aware vertex gain K1 (speed-triangle vertex 1) on r (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="aware_K1_p" valueReference="154" description="Actuator-aware vertex gain K1 (speed-triangle vertex 1) on p (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="aware_K1_delta" valueReference="155" description="Actuator-aware vertex gain K1 (speed-triangle vertex 1) on delta (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="aware_K2_int_ey" valueReference="156" description="Actuator-aware vertex gain K2 (speed-triangle vertex 2) on int_ey (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="aware_K2_ey" valueReference="157" description="Actuator-aware vertex gain K2 (speed-triangle vertex 2) on ey (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="aware_K2_epsi" valueReference="158" description="Actuator-aware vertex gain K2 (speed-triangle vertex 2) on epsi (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="aware_K2_vy" valueReference="159" description="Actuator-aware vertex gain K2 (speed-triangle vertex 2) on vy (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="aware_K2_r" valueReference="160" description="Actuator-aware vertex gain K2 (speed-triangle vertex 2) on r (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="aware_K2_p" valueReference="161" description="Actuator-aware vertex gain K2 (speed-triangle vertex 2) on p (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="aware_K2_delta" valueReference="162" description="Actuator-aware vertex gain K2 (speed-triangle vertex 2) on delta (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="aware_K3_int_ey" valueReference="163" description="Actuator-aware vertex gain K3 (speed-triangle vertex 3) on int_ey (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="aware_K3_ey" valueReference="164" description="Actuator-aware vertex gain K3 (speed-triangle vertex 3) on ey (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="aware_K3_epsi" valueReference="165" description="Actuator-aware vertex gain K3 (speed-triangle vertex 3) on epsi (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="aware_K3_vy" valueReference="166" description="Actuator-aware vertex gain K3 (speed-triangle vertex 3) on vy (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="aware_K3_r" valueReference="167" description="Actuator-aware vertex gain K3 (speed-triangle vertex 3) on r (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="aware_K3_p" valueReference="168" description="Actuator-aware vertex gain K3 (speed-triangle vertex 3) on p (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="aware_K3_delta" valueReference="169" description="Actuator-aware vertex gain K3 (speed-triangle vertex 3) on delta (docs/controller.md section 7; lateral_design = 2, controllers 1 and 2; 0 otherwise)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="path_end_mode" valueReference="170" description="Behaviour past the end of the path (output path_end true): 1 = keep following the end tangent and brake to a stop at the speed profile&apos;s deceleration limit, fmi2DoStep returns fmi2OK (a master stepping to a fixed stop time past the end finishes); 2 = the next fmi2DoStep returns fmi2Discard with fmi2Terminated = true" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="mpc_qp_solver" valueReference="171" description="QP solver of the MPC (controller 5): 1 = clarabel, 2 = the native dense interior-point solver (default: the same QP in its dense form; no heap allocation per sample; plans within 5e-4 rad of clarabel&apos;s, docs/controller.md section 2.10)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="50"/>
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
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

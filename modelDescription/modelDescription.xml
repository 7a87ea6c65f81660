<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PoleVault" guid="{ff3043b3-2e96-8495-9e94-b45459a6b6ae}" description="Finite-element simulation of pole vaulting after Drücker, Schneider, Ghothra and Bargmann, Sports Engineering 21:85-93 (2018): a corotational beam pole planted in the box and a point-mass vaulter whose relative motion at the pole tip follows the reference vault or external inputs" version="0.1.0" license="MIT" generationTool="polevault-fmu 0.1.0 (Rust; generated from the variable table by fmi2)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PoleVault" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="cm">
      <BaseUnit m="1" factor="0.01"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m2">
      <BaseUnit kg="1" m="3" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="GPa" factor="1e-9"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="1">
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="MotionSource" description="Where the vaulter&apos;s relative motion in the tip frame x2-y2 comes from">
      <Enumeration>
        <Item name="reference" value="1" description="The built-in reference vault: f(phi), then f(h_m,rel) (Eq. 4)"/>
        <Item name="external" value="2" description="The inputs input.xRel, input.yRel and input.release"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="PoleVelocity" description="How the pole starts moving">
      <Enumeration>
        <Item name="presimulated" value="1" description="Cubic velocity profile fitted to a pre-simulation with the pole density reduced by 1e-6"/>
        <Item name="atRest" value="2" description="Pole at rest; only the vaulter&apos;s mass has the take-off velocity"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="PoleModel" description="How the pole is discretised">
      <Enumeration>
        <Item name="beam" value="1" description="Corotational Euler-Bernoulli beam elements along the axis (pole.nElements)"/>
        <Item name="continuum" value="2" description="3D Neo-Hookean hexahedral tube, one-point integration with hourglass control (pole.nCirc x pole.nWall x pole.nAxial)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Interpolation" description="How the reference COM tables f(phi), f(h_m,rel) are interpolated between keyframes">
      <Enumeration>
        <Item name="linear" value="1" description="Straight lines between keyframes, as in the paper (the relative velocity jumps at keyframes)"/>
        <Item name="monotoneCubic" value="2" description="C1 monotone cubic (Fritsch-Carlson) through the same keyframes"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="StiffnessFrom" description="Where the pole stiffness comes from">
      <Enumeration>
        <Item name="youngsModulus" value="1" description="pole.E as given (the paper)"/>
        <Item name="flexNumber" value="2" description="pole.E calibrated so that the simulated flex test gives pole.flexTarget"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ReferenceSet" description="Keyframe set of the reference vault">
      <Enumeration>
        <Item name="drucker2018" value="1" description="resources/reference_vault.csv: postures after Druecker et al. (2018), section 2.1"/>
        <Item name="retimed" value="2" description="resources/retimed_vault.csv: the same postures re-timed towards the timing of real vaults"/>
        <Item name="realTime" value="3" description="resources/realtime_vault.csv: re-timed to the timing of real vaults for the scenario of pole and loss parameters on its &apos;# scenario:&apos; line (the FMU warns at initialisation where the parameters differ)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ProfileSource" description="Where the pole&apos;s profile along its length comes from">
      <Enumeration>
        <Item name="standard" value="1" description="The standard profile of the parameters: linear taper (pole.radiusTipRatio, pole.thicknessTipRatio) and raised-cosine stiffness bump (pole.stiffnessBump)"/>
        <Item name="table" value="2" description="resources/pole_profile.csv: radius, wall and modulus ratios at stations along the pole, linear between them"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: illegal call sequences, invalid arguments, failed initialisation (status fmi2Error / fmi2Fatal)."/>
    <Category name="logStatusWarning" description="Warnings and discarded steps (status fmi2Warning / fmi2Discard), e.g. a missing resource file."/>
    <Category name="logEvents" description="Vault events: phase switch, pole release, maximum height."/>
    <Category name="logSolver" description="Solver statistics: Newton iterations, step cuts."/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.5" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="pole.length" valueReference="1" description="Pole length L" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="4.2"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="pole.radius" valueReference="2" description="Outer radius R of the pole tube" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.0" start="0.021"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="pole.thickness" valueReference="3" description="Wall thickness t of the pole tube" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.0" start="0.0025"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="pole.density" valueReference="4" description="Density of the pole material" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.0" start="1887.5"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="pole.poisson" valueReference="5" description="Poisson&apos;s ratio of the pole material" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-1.0" max="0.5" start="0.285"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="pole.E" valueReference="6" description="Young&apos;s modulus E of the pole material" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="GPa" min="0.0" start="37500000000.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="pole.nElements" valueReference="7" description="Number of beam elements along the pole" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="1000" start="40"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="pole.initialAngle" valueReference="8" description="Chord angle of the pole above the horizontal at take-off (start of the simulation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5707963267948966" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="pole.initialVelocity" valueReference="9" description="Initial pole velocity: pre-simulated profile or pole at rest" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="PoleVelocity" start="1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="vaulter.mass" valueReference="10" description="Point mass of the vaulter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="80.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="vaulter.takeoffSpeed" valueReference="11" description="Take-off speed v0 of the vaulter&apos;s mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="vaulter.takeoffAngle" valueReference="12" description="Take-off angle of the mass velocity above the horizontal" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0.3141592653589793"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="vaulter.motionSource" valueReference="13" description="Source of the vaulter&apos;s relative motion: the built-in reference vault or the inputs" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="MotionSource" start="1"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="control.switchAngle" valueReference="14" description="Pole chord angle phi at which the control switches from f(phi) to f(h_m,rel) (Eq. 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5707963267948966" start="1.0471975511965976"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="control.releaseHeight" valueReference="15" description="Relative height h_m,rel = h_m / L at which the vaulter releases the pole" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" start="1.1"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="gravity" valueReference="16" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="solver.timeStep" valueReference="17" description="Internal solver time step (upper bound; the solver may cut it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="10.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="solver.rhoInf" valueReference="18" description="Spectral radius at infinite frequency of the generalized-alpha integrator (1 = no numerical damping)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.8"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="solver.tolerance" valueReference="19" description="Relative Newton tolerance on the scaled residual and increment" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="1e-8"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="control.interpolation" valueReference="20" description="Interpolation of the reference COM tables between keyframes: linear (the paper) or monotone cubic" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Interpolation" start="2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="pole.stiffnessFrom" valueReference="21" description="Where the pole stiffness comes from: pole.E as given, or pole.E calibrated to the flex number pole.flexTarget" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="StiffnessFrom" start="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="pole.flexTarget" valueReference="22" description="Flex number (cm) the pole is calibrated to when pole.stiffnessFrom = flexNumber" causality="parameter" variability="fixed" initial="exact">
      <Real unit="cm" min="0.0" start="15.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="flexTest.mass" valueReference="23" description="Mass hung at mid-span in the flex test" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="22.7"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="flexTest.overhang" valueReference="24" description="Distance of each flex-test support from its pole end (span = length - 2 overhang)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="pole.radiusTipRatio" valueReference="25" description="Outer radius at the tip over pole.radius at the base (linear taper; 1 = uniform)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="2.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="pole.thicknessTipRatio" valueReference="26" description="Wall thickness at the tip over pole.thickness at the base (linear taper; 1 = uniform)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="2.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="pole.stiffnessBump" valueReference="27" description="Amplitude A of the raised-cosine stiffness multiplier 1 + A at its centre (0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-0.9" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="pole.stiffnessBumpWidth" valueReference="28" description="Width of the raised-cosine stiffness bump as a fraction of the pole length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="2.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="pole.stiffnessBumpCenter" valueReference="29" description="Centre of the stiffness bump as a fraction of the pole length from the base" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="pole.preBend" valueReference="30" description="Sag at mid-chord of the unloaded pole (half sine; &gt; 0 on the side the vault bends it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="pole.lossFactor" valueReference="31" description="Material loss factor of the pole at pole.lossFrequency (stiffness-proportional damping; 0 = elastic)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="pole.lossFrequency" valueReference="32" description="Frequency at which the pole damping has the loss factor pole.lossFactor" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="vaulter.plantLoss" valueReference="33" description="Fraction of the take-off kinetic energy of the mass lost at the plant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="box.frictionMoment" valueReference="34" description="Coulomb friction moment resisting the pole&apos;s rotation in the box (0 = frictionless)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="vaulter.maxForce" valueReference="35" description="Largest connector force the muscles give while doing positive work (the prescribed motion slows down at it; 0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="vaulter.maxPower" valueReference="36" description="Largest power F.v_rel the muscles give through the connector (the prescribed motion slows down at it; 0 = no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="pole.model" valueReference="40" description="Discretisation of the pole: corotational beams or 3D Neo-Hookean solid elements" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="PoleModel" start="1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="pole.nCirc" valueReference="41" description="Continuum pole: solid elements around the full circumference (even)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="8" max="256" start="24"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="pole.nWall" valueReference="42" description="Continuum pole: solid elements through the wall" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="16" start="2"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="pole.nAxial" valueReference="43" description="Continuum pole: solid elements along the axis" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="2000" start="60"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="vaulter.reference" valueReference="44" description="Keyframe set of the reference vault: drucker2018 (the paper&apos;s postures), retimed (re-timed towards real vaults) or realTime (re-timed with its scenario of pole and loss parameters to the timing of real vaults)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ReferenceSet" start="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="pole.profile" valueReference="45" description="Profile of the pole along its length: standard (pole.radiusTipRatio, pole.thicknessTipRatio, pole.stiffnessBump) or table (resources/pole_profile.csv: radius, wall and modulus ratios along the pole)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ProfileSource" start="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="vaulter.applyScenario" valueReference="99" description="true: every parameter named on the &apos;# scenario:&apos; line of the vaulter.reference keyframe file (in resources/) that the importer does not set takes the scenario&apos;s value" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="pole.EI" valueReference="100" description="Bending stiffness EI of the pole at mid-length (modulus used, profile)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N.m2"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="pole.flexNumber" valueReference="101" description="Flex number: mid-span deflection of the simulated flex test (flexTest.mass at mid-span, pinned supports flexTest.overhang from the ends)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="cm"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="pole.bucklingLoad" valueReference="102" description="Euler buckling load pi^2 EI / L^2 of the pinned-pinned pole (mid-length EI)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="pole.modulusUsed" valueReference="103" description="Base Young&apos;s modulus the pole is built with: pole.E, or calibrated so that the flex number is pole.flexTarget" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="vault.validXMin" valueReference="104" description="Valid trial (vault.valid): the least distance behind the box at which the maximum height may lie (section 3)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="vault.validXMax" valueReference="105" description="Valid trial (vault.valid): the greatest distance behind the box at which the maximum height may lie (section 3)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="input.xRel" valueReference="200" description="Vaulter&apos;s mass position along the tip-frame axis x2 (vaulter.motionSource = external). Set at communication point t_c, it acts from t_c on: the FMU predicts the motion over the step by a cubic that is exact for a driver moving along a cubic (without der(input.xRel): the cubic through the last four values, for one sampling interval, straight beyond); once fmi2SetRealInputDerivatives has been called for it (orders 1 and 2), the master&apos;s own polynomial u_c + u&apos;(t - t_c) (+ u&apos;&apos;(t - t_c)^2/2) instead. The connector joins the prediction from the motion it enforced until t_c within one sampling interval (at most 0.01 s; position and rate continuous; at once if the value lies on the previous line u_prev + u&apos;_prev (t_c - t_prev)). Enforced speed at most 25 m/s, distance at most 3 m. Ignored after the release" causality="input" variability="continuous">
      <Real unit="m" start="-1.04111127707066"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="input.yRel" valueReference="201" description="Vaulter&apos;s mass position along the tip-frame axis y2 (vaulter.motionSource = external); as input.xRel, with der(input.yRel)" causality="input" variability="continuous">
      <Real unit="m" start="0.30961981216240925"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="input.release" valueReference="202" description="true: the vaulter releases the pole at the start of the next fmi2DoStep (vaulter.motionSource = external); from then on input.xRel and input.yRel are not used" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="mass.x" valueReference="300" description="Horizontal position of the vaulter&apos;s mass (global frame, origin at the planting box)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="mass.y" valueReference="301" description="Height of the vaulter&apos;s mass above the ground" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="mass.vx" valueReference="302" description="Horizontal velocity of the vaulter&apos;s mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="mass.vy" valueReference="303" description="Vertical velocity of the vaulter&apos;s mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="mass.ax" valueReference="304" description="Horizontal acceleration of the vaulter&apos;s mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="mass.ay" valueReference="305" description="Vertical acceleration of the vaulter&apos;s mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="tip.x" valueReference="306" description="Horizontal position of the pole tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="tip.y" valueReference="307" description="Height of the pole tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="pole.chordAngle" valueReference="308" description="Chord angle phi of the pole above the horizontal (Eq. 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="pole.chordLength" valueReference="309" description="Distance from the pole&apos;s box end to its tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="pole.chordShortening" valueReference="310" description="Relative chord shortening 1 - chord / L" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="vaulter.hRel" valueReference="311" description="Relative height h_m,rel = h_m / L of the vaulter&apos;s mass (Eq. 3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="vaulter.xRel" valueReference="312" description="Enforced position of the mass along the tip-frame axis x2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="vaulter.yRel" valueReference="313" description="Enforced position of the mass along the tip-frame axis y2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="connector.fx" valueReference="314" description="Horizontal force the connector exerts on the vaulter&apos;s mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="connector.fy" valueReference="315" description="Vertical force the connector exerts on the vaulter&apos;s mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="connector.moment" valueReference="316" description="Moment the connector exerts on the pole tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="box.fx" valueReference="317" description="Horizontal reaction force of the planting box on the pole" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="box.fy" valueReference="318" description="Vertical reaction force of the planting box on the pole" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="energy.kineticMass" valueReference="319" description="Kinetic energy of the vaulter&apos;s mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="energy.kineticPole" valueReference="320" description="Kinetic energy of the pole" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="energy.strain" valueReference="321" description="Strain energy stored in the pole" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="energy.potential" valueReference="322" description="Potential energy of mass and pole in the gravity field" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="energy.connectorWork" valueReference="323" description="Work done on the system by the connector (the vaulter&apos;s muscles) since the start" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="energy.residual" valueReference="324" description="Energy balance residual: (kinetic + strain + potential) - initial - connector work + damping + friction" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="vault.phase" valueReference="325" description="Phase of the vault: 1 = control by the pole angle, 2 = control by the relative height, 3 = flight" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="vault.released" valueReference="326" description="true once the vaulter has released the pole" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="vault.releaseTime" valueReference="327" description="Time of the pole release (-1 before it)" causality="output" variability="discrete" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="vault.hMax" valueReference="328" description="Running maximum of the mass height since take-off" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="vault.xAtHMax" valueReference="329" description="Horizontal position of the mass where its running maximum height was reached" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="vault.valid" valueReference="330" description="Valid trial: the maximum height is reached 0 to 0.8 m behind the box" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="pole.maxChordShortening" valueReference="331" description="Largest relative chord shortening seen so far" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="pole.timeMaxChordShortening" valueReference="332" description="Time of the largest chord shortening" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="pole.maxBendingStrain" valueReference="333" description="Largest bending strain |kappa| R seen so far" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="vault.releaseX" valueReference="334" description="x-position of the mass at the release (0 before it)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="vault.releaseY" valueReference="335" description="Height of the mass at the release (0 before it)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="vault.releaseVx" valueReference="336" description="Horizontal velocity of the mass at the release (0 before it)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="vault.releaseVy" valueReference="337" description="Vertical velocity of the mass at the release (0 before it)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="energy.damping" valueReference="338" description="Energy dissipated by the pole&apos;s material damping since the start (pole.lossFactor)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="energy.friction" valueReference="339" description="Energy dissipated by friction in the box since the start (box.frictionMoment)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="energy.plantLoss" valueReference="340" description="Kinetic energy of the mass lost at the plant (vaulter.plantLoss), before the initial energy" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="vaulter.limitTime" valueReference="341" description="Time during which the muscle limit (vaulter.maxForce, vaulter.maxPower) slowed the prescribed relative motion" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="vaulter.maxMuscleForce" valueReference="342" description="Largest connector force on the mass in a step in which the muscles did positive work" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="vaulter.maxMusclePower" valueReference="343" description="Largest power F.v_rel the muscles gave through the connector in a step" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="pole.maxAxialStrain" valueReference="350" description="Axial (fibre) strain of largest magnitude in the pole now, signed (continuum: logarithmic, outside 5 R of the ends; beam: |kappa| R)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="pole.maxAxialStrainPosition" valueReference="351" description="Position of pole.maxAxialStrain along the pole from the base (beam: 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="pole.maxAxialStress" valueReference="352" description="Axial Cauchy stress of largest magnitude in the pole now, signed (beam: E times pole.maxAxialStrain)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="pole.maxAxialStressPosition" valueReference="353" description="Position of pole.maxAxialStress along the pole from the base (beam: 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="pole.maxVonMises" valueReference="354" description="Largest von Mises stress in the pole wall now (beam: the uniaxial fibre stress)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="pole.maxVonMisesPosition" valueReference="355" description="Position of pole.maxVonMises along the pole from the base (beam: 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="energy.artificial" valueReference="356" description="Artificial (hourglass) energy of the continuum pole, included in energy.strain (beam: 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="tip.angle" valueReference="360" description="Angle psi of the tip frame x2-y2 above the horizontal: the pole&apos;s tangent at the upper tip, the frame of input.xRel, input.yRel" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="tip.vx" valueReference="361" description="Horizontal velocity of the upper pole tip (the origin of x2-y2, where the hands hold)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="tip.vy" valueReference="362" description="Vertical velocity of the upper pole tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="tip.ax" valueReference="363" description="Horizontal acceleration of the upper pole tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="tip.ay" valueReference="364" description="Vertical acceleration of the upper pole tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="tip.angularVelocity" valueReference="365" description="Angular velocity d(tip.angle)/dt of the tip frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="tip.angularAcceleration" valueReference="366" description="Angular acceleration of the tip frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="pole.shape.x[1]" valueReference="400" description="Global x of pole station 1 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="pole.shape.x[2]" valueReference="401" description="Global x of pole station 2 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="pole.shape.x[3]" valueReference="402" description="Global x of pole station 3 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="pole.shape.x[4]" valueReference="403" description="Global x of pole station 4 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="pole.shape.x[5]" valueReference="404" description="Global x of pole station 5 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="pole.shape.x[6]" valueReference="405" description="Global x of pole station 6 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="pole.shape.x[7]" valueReference="406" description="Global x of pole station 7 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="pole.shape.x[8]" valueReference="407" description="Global x of pole station 8 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="pole.shape.x[9]" valueReference="408" description="Global x of pole station 9 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="pole.shape.x[10]" valueReference="409" description="Global x of pole station 10 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="pole.shape.x[11]" valueReference="410" description="Global x of pole station 11 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="pole.shape.y[1]" valueReference="420" description="Global y of pole station 1 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="pole.shape.y[2]" valueReference="421" description="Global y of pole station 2 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="pole.shape.y[3]" valueReference="422" description="Global y of pole station 3 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="pole.shape.y[4]" valueReference="423" description="Global y of pole station 4 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="pole.shape.y[5]" valueReference="424" description="Global y of pole station 5 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="pole.shape.y[6]" valueReference="425" description="Global y of pole station 6 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="pole.shape.y[7]" valueReference="426" description="Global y of pole station 7 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="pole.shape.y[8]" valueReference="427" description="Global y of pole station 8 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="pole.shape.y[9]" valueReference="428" description="Global y of pole station 9 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="pole.shape.y[10]" valueReference="429" description="Global y of pole station 10 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="pole.shape.y[11]" valueReference="430" description="Global y of pole station 11 of 11, equally spaced along the pole from the box (1) to the tip (11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="44" dependencies="1 2 3 5 6 7 21 22 23 24 25 26 27 28 29 30 37 38 39 40"/>
      <Unknown index="45" dependencies="1 2 3 5 6 7 21 22 23 24 25 26 27 28 29 30 37 38 39 40"/>
      <Unknown index="46" dependencies="1 2 3 5 6 7 21 22 23 24 25 26 27 28 29 30 37 38 39 40"/>
      <Unknown index="47" dependencies="1 2 3 5 6 7 21 22 23 24 25 26 27 28 29 30 37 38 39 40"/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="106" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="107" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="108" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="112" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="113" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="116" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="117" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="118" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="119" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="120" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="121" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="122" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="123" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="124" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="125" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="126" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="127" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="128" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="129" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="130" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="131" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
      <Unknown index="132" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 50 51"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

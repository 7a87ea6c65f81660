<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Vaulter" guid="{929ac5e0-1884-8fa5-9010-e50737721ad4}" description="The six-segment vaulter of Druecker, Schneider, Ghothra and Bargmann, Sports Engineering 21:85-93 (2018), Table 1 and Eq. 1, with its technique control (Eq. 4 on the reference keyframes, the switch and the release rule): from the pole&apos;s chord angle and the relative height of the mass (PoleVault.fmu) to the prescribed mass-centre position in the tip frame and the release" version="0.1.0" license="MIT" generationTool="vaulter 0.1.0 (Rust; generated from the variable table by fmi2)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Vaulter" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1">
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Interpolation" description="How the reference COM tables f(phi), f(h_m,rel) are interpolated between keyframes">
      <Enumeration>
        <Item name="linear" value="1" description="Straight lines between keyframes, as in the paper (the relative velocity jumps at keyframes)"/>
        <Item name="monotoneCubic" value="2" description="C1 monotone cubic (Fritsch-Carlson) through the same keyframes"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ReferenceSet" description="Keyframe set of the reference vault">
      <Enumeration>
        <Item name="drucker2018" value="1" description="resources/reference_vault.csv: postures after Druecker et al. (2018), section 2.1"/>
        <Item name="retimed" value="2" description="resources/retimed_vault.csv: the same postures re-timed towards the timing of real vaults"/>
        <Item name="realTime" value="3" description="resources/realtime_vault.csv: re-timed to the timing of real vaults for the scenario of pole and loss parameters on its &apos;# scenario:&apos; line (the FMU warns at initialisation where the parameters differ)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: illegal call sequences, invalid arguments (status fmi2Error / fmi2Fatal)."/>
    <Category name="logStatusWarning" description="Warnings and discarded steps (status fmi2Warning / fmi2Discard)."/>
    <Category name="logEvents" description="Technique events: phase switch, release."/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.5" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="control.switchAngle" valueReference="1" description="Pole chord angle phi at which the control switches from f(phi) to f(h_m,rel) (Eq. 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5707963267948966" start="1.0471975511965976"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="control.releaseHeight" valueReference="2" description="Relative height h_m,rel = h_m / L at which the vaulter releases the pole" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" start="1.1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="control.interpolation" valueReference="3" description="Interpolation of the reference COM tables between keyframes: linear (the paper) or monotone cubic" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Interpolation" start="2"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="vaulter.useJointAngles" valueReference="4" description="true: the posture is the inputs vaulter.theta1..6 (Eq. 1) instead of the built-in technique (Eq. 4)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="vaulter.reference" valueReference="5" description="Keyframe set of the technique: drucker2018 (the paper&apos;s postures), retimed or realTime (re-timed towards real vaults; realTime for its scenario of PoleVault parameters); as PoleVault.fmu&apos;s vaulter.reference" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ReferenceSet" start="1"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="pole.chordAngle" valueReference="200" description="Chord angle phi of the pole above the horizontal (Eq. 3): PoleVault.fmu&apos;s pole.chordAngle" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="vaulter.hRel" valueReference="201" description="Relative height h_m,rel = h_m / L of the vaulter&apos;s mass (Eq. 3): PoleVault.fmu&apos;s vaulter.hRel" causality="input" variability="continuous">
      <Real unit="1" start="0.3125"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="vaulter.theta1" valueReference="202" description="Joint angle theta1 (rad; the column theta1_deg of reference_vault.csv); used when vaulter.useJointAngles = true" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="2.8448866807507573"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="vaulter.theta2" valueReference="203" description="Joint angle theta2 (rad; the column theta2_deg of reference_vault.csv); used when vaulter.useJointAngles = true" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="vaulter.theta3" valueReference="204" description="Joint angle theta3 (rad; the column theta3_deg of reference_vault.csv); used when vaulter.useJointAngles = true" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.017453292519943295"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="vaulter.theta4" valueReference="205" description="Joint angle theta4 (rad; the column theta4_deg of reference_vault.csv); used when vaulter.useJointAngles = true" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="vaulter.theta5" valueReference="206" description="Joint angle theta5 (rad; the column theta5_deg of reference_vault.csv); used when vaulter.useJointAngles = true" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.15707963267948966"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="vaulter.theta6" valueReference="207" description="Joint angle theta6 (rad; the column theta6_deg of reference_vault.csv); used when vaulter.useJointAngles = true" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="-0.6283185307179586"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="vaulter.xRel" valueReference="300" description="Prescribed mass-centre position along the tip-frame axis x2 (to PoleVault.fmu&apos;s input.xRel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="vaulter.yRel" valueReference="301" description="Prescribed mass-centre position along the tip-frame axis y2 (to PoleVault.fmu&apos;s input.yRel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="vaulter.vxRel" valueReference="302" description="Time derivative of vaulter.xRel" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="vaulter.vyRel" valueReference="303" description="Time derivative of vaulter.yRel" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="vaulter.release" valueReference="304" description="true once the vaulter releases the pole (to PoleVault.fmu&apos;s input.release)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="vault.phase" valueReference="305" description="Phase of the technique: 1 = control by the pole angle, 2 = control by the relative height, 3 = flight" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="body.x[1]" valueReference="310" description="x in the tip frame x2-y2 of body point 1 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="body.x[2]" valueReference="311" description="x in the tip frame x2-y2 of body point 2 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="body.x[3]" valueReference="312" description="x in the tip frame x2-y2 of body point 3 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="body.x[4]" valueReference="313" description="x in the tip frame x2-y2 of body point 4 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="body.x[5]" valueReference="314" description="x in the tip frame x2-y2 of body point 5 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="body.x[6]" valueReference="315" description="x in the tip frame x2-y2 of body point 6 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="body.x[7]" valueReference="316" description="x in the tip frame x2-y2 of body point 7 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="body.y[1]" valueReference="320" description="y in the tip frame x2-y2 of body point 1 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="body.y[2]" valueReference="321" description="y in the tip frame x2-y2 of body point 2 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="body.y[3]" valueReference="322" description="y in the tip frame x2-y2 of body point 3 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="body.y[4]" valueReference="323" description="y in the tip frame x2-y2 of body point 4 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="body.y[5]" valueReference="324" description="y in the tip frame x2-y2 of body point 5 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="body.y[6]" valueReference="325" description="y in the tip frame x2-y2 of body point 6 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="body.y[7]" valueReference="326" description="y in the tip frame x2-y2 of body point 7 of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="msd_coupled" instantiationToken="{b0f879d640dfafb1-mimic}" description="mass m2 on spring k2 / damper c2, coupled to mass 1 by kc / cc; outputs the coupling force" generationTool="mimic 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="msd_coupled" canHandleVariableCommunicationStepSize="true" canReturnEarlyAfterIntermediateUpdate="false" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="N"/>
    <Unit name="N.s/m"/>
    <Unit name="N/m"/>
    <Unit name="kg"/>
    <Unit name="m"/>
    <Unit name="m/s"/>
  </UnitDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="10" causality="independent" variability="continuous" description="simulation time"/>
    <Float64 name="m" valueReference="0" causality="parameter" variability="fixed" initial="exact" unit="kg" start="1"/>
    <Float64 name="k" valueReference="1" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="10"/>
    <Float64 name="c" valueReference="2" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="0.1"/>
    <Float64 name="kc" valueReference="3" causality="parameter" variability="tunable" initial="exact" unit="N/m" start="100"/>
    <Float64 name="cc" valueReference="4" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" start="1"/>
    <Float64 name="x_in" valueReference="5" description="position of mass 1" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="v_in" valueReference="6" description="velocity of mass 1" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="F" valueReference="7" description="coupling force on mass 1" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="x" valueReference="8" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="v" valueReference="9" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies="5 6"/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
  </ModelStructure>
</fmiModelDescription>

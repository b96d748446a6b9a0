<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="bouncing_ball" instantiationToken="{0d4f951bdec76483-mimic}" description="bouncing ball with restitution; returns early at each impact when allowed" generationTool="mimic 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="bouncing_ball" canHandleVariableCommunicationStepSize="true" canReturnEarlyAfterIntermediateUpdate="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m"/>
    <Unit name="m/s"/>
    <Unit name="m/s2"/>
    <Unit name="s"/>
  </UnitDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="6" causality="independent" variability="continuous" description="simulation time"/>
    <Float64 name="g" valueReference="0" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="9.81"/>
    <Float64 name="e" valueReference="1" description="coefficient of restitution" causality="parameter" variability="fixed" initial="exact" start="0.8"/>
    <Float64 name="h" valueReference="2" description="height" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="v" valueReference="3" description="vertical velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Int64 name="impacts" valueReference="4" description="number of impacts so far" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="last_impact" valueReference="5" description="time of the latest impact" causality="output" variability="continuous" initial="calculated" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<!-- Dahlquist3: x' = -k x, x(0) = x0; one explicit Euler step per communication step,
     so after n steps of size h: x = x0 (1 - k h)^n. Source: src/models/Dahlquist.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Dahlquist3"
  description="Dahlquist test equation x' = -k x (explicit Euler)"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{29858894-1f16-4cf5-993c-4baa277b0e74}">
  <CoSimulation
    modelIdentifier="Dahlquist3"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"/>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="State; x = x0 at initialization"/>
    <Float64 name="k" valueReference="2" causality="parameter" variability="fixed" start="1" description="Decay rate"/>
    <Float64 name="x0" valueReference="3" causality="parameter" variability="fixed" start="1" description="Initial value of x"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies="3"/>
  </ModelStructure>
</fmiModelDescription>
